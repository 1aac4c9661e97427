/* Poisson-disc tap sets on the unit disc, used besides the centre sample; shared by C and GLSL
 * through NACRE_P (vec2 in GLSL, an initializer in C). taps = 1 means the centre sample alone
 * (the 1-entry set is never read). The 12-tap set is the talk's; the others were made once by
 * best-candidate sampling with a fixed seed.
 *
 * Every set is centred: its taps sum to zero, so with the centre sample the mean offset is 0
 * (to the 6 printed decimals, under 3e-7 of the radius). The sets as sampled were not: with the
 * centre their means lay 0.072 (4 taps), 0.097 (8), 0.101 (12), 0.014 (16), 0.054 (32) and
 * 0.018 (64) of the radius off it, always the same way, so every light-map propagation step
 * moved the light by that much (3.1 radii over 31 steps at 12 taps), and the base blur and the
 * normal taps shifted what they read likewise. Each set was shifted by minus its taps' mean and
 * scaled so its outermost tap lies on the unit circle again (by 1/1.0713, 1/1.0747, 1/1.0086,
 * 1/1.0063, 1/1.0540, 1/1.0138). Centring fixes every use at no cost; rotating the sets from
 * layer to layer would only have bounded the propagation's drift (to about one step's offset)
 * and left the base blur and the normal taps, each applied once, off centre. It also brought
 * the sets' second moment with the centre, E|p|^2, nearer the exact disc's 1/2 (the reference's
 * blur): 0.793, 0.722, 0.646, 0.642, 0.595, 0.545 before, 0.686, 0.616, 0.625, 0.634, 0.533,
 * 0.529 after. NACRE_POISSON_12_TALK_LIST keeps the talk's vTaps as published;
 * tests/test_render_drift.c checks that the 12-tap set is derived from them this way. */
#ifndef NACRE_POISSON_H
#define NACRE_POISSON_H

#define NACRE_POISSON_1_LIST \
    NACRE_P(0.500000, 0.000000)

#define NACRE_POISSON_4_LIST \
    NACRE_P(-0.797047, 0.603918), \
    NACRE_P(-0.521984, -0.711630), \
    NACRE_P(0.639040, -0.567410), \
    NACRE_P(0.679991, 0.675123)

#define NACRE_POISSON_8_LIST \
    NACRE_P(0.096876, 0.818840), \
    NACRE_P(-0.862145, -0.506662), \
    NACRE_P(0.681784, -0.681950), \
    NACRE_P(0.841268, 0.159243), \
    NACRE_P(-0.768323, 0.450096), \
    NACRE_P(-0.098324, -0.971728), \
    NACRE_P(0.346662, 0.312979), \
    NACRE_P(-0.237800, 0.419183)

#define NACRE_POISSON_12_LIST \
    NACRE_P(-0.353614, -0.298561), \
    NACRE_P(-0.863151, 0.030828), \
    NACRE_P(-0.720155, 0.557007), \
    NACRE_P(-0.231798, 0.719187), \
    NACRE_P(0.923918, -0.089537), \
    NACRE_P(0.439193, -0.372142), \
    NACRE_P(0.484822, 0.864242), \
    NACRE_P(0.153683, -0.781707), \
    NACRE_P(0.472900, 0.167653), \
    NACRE_P(0.858562, 0.512710), \
    NACRE_P(-0.349379, -0.820860), \
    NACRE_P(-0.814982, -0.488819)

/* The talk's 12 taps as published, before centring (not sampled by any shader). */
#define NACRE_POISSON_12_TALK_LIST \
    NACRE_P(-0.326212, -0.405810), \
    NACRE_P(-0.840144, -0.073580), \
    NACRE_P(-0.695914, 0.457137), \
    NACRE_P(-0.203345, 0.620716), \
    NACRE_P(0.962340, -0.194983), \
    NACRE_P(0.473434, -0.480026), \
    NACRE_P(0.519456, 0.767022), \
    NACRE_P(0.185461, -0.893124), \
    NACRE_P(0.507431, 0.064425), \
    NACRE_P(0.896420, 0.412458), \
    NACRE_P(-0.321940, -0.932615), \
    NACRE_P(-0.791559, -0.597710)

#define NACRE_POISSON_16_LIST \
    NACRE_P(0.424057, -0.902541), \
    NACRE_P(0.211507, 0.950557), \
    NACRE_P(-0.597761, -0.801674), \
    NACRE_P(0.968512, 0.113186), \
    NACRE_P(-0.976715, 0.183666), \
    NACRE_P(-0.346245, 0.560476), \
    NACRE_P(0.816622, -0.475957), \
    NACRE_P(0.449131, 0.333868), \
    NACRE_P(-0.589231, -0.207045), \
    NACRE_P(-0.102787, -0.562274), \
    NACRE_P(0.380513, -0.269853), \
    NACRE_P(0.584391, 0.767499), \
    NACRE_P(-0.109780, -0.971011), \
    NACRE_P(-0.377807, 0.144767), \
    NACRE_P(0.054662, 0.568647), \
    NACRE_P(-0.789067, 0.567690)

#define NACRE_POISSON_32_LIST \
    NACRE_P(-0.877464, 0.351171), \
    NACRE_P(0.187532, 0.873923), \
    NACRE_P(0.918401, 0.073951), \
    NACRE_P(-0.232178, -0.972673), \
    NACRE_P(0.565418, -0.680213), \
    NACRE_P(-0.773570, -0.420954), \
    NACRE_P(-0.418401, 0.747732), \
    NACRE_P(0.423923, 0.313968), \
    NACRE_P(-0.032442, -0.544063), \
    NACRE_P(-0.377757, 0.252626), \
    NACRE_P(0.478888, -0.144166), \
    NACRE_P(0.218237, -0.953433), \
    NACRE_P(0.022680, 0.464295), \
    NACRE_P(-0.386609, -0.268487), \
    NACRE_P(0.797841, -0.387176), \
    NACRE_P(-0.572108, -0.769574), \
    NACRE_P(-0.916644, -0.061249), \
    NACRE_P(0.250232, -0.389816), \
    NACRE_P(0.653531, 0.614233), \
    NACRE_P(-0.107888, 0.855434), \
    NACRE_P(0.161960, 0.210609), \
    NACRE_P(-0.671035, 0.092263), \
    NACRE_P(-0.345292, -0.578508), \
    NACRE_P(-0.580614, 0.483135), \
    NACRE_P(0.709807, 0.340464), \
    NACRE_P(0.245438, -0.676840), \
    NACRE_P(0.368223, 0.628640), \
    NACRE_P(-0.284749, 0.522947), \
    NACRE_P(-0.112102, 0.216098), \
    NACRE_P(0.741794, -0.120832), \
    NACRE_P(0.594303, 0.110160), \
    NACRE_P(-0.649352, -0.183665)

#define NACRE_POISSON_64_LIST \
    NACRE_P(-0.424755, 0.902375), \
    NACRE_P(0.960715, -0.122564), \
    NACRE_P(-0.518453, -0.830219), \
    NACRE_P(0.604097, 0.758886), \
    NACRE_P(0.417507, -0.875926), \
    NACRE_P(-0.986460, -0.017278), \
    NACRE_P(-0.503633, 0.255463), \
    NACRE_P(0.092032, 0.566654), \
    NACRE_P(0.399340, -0.343148), \
    NACRE_P(-0.544869, -0.296469), \
    NACRE_P(0.604311, 0.251337), \
    NACRE_P(-0.031663, -0.879082), \
    NACRE_P(-0.864047, 0.494657), \
    NACRE_P(-0.124749, -0.449508), \
    NACRE_P(0.074097, 0.975534), \
    NACRE_P(0.728612, -0.576806), \
    NACRE_P(-0.805612, -0.528767), \
    NACRE_P(-0.252061, 0.494150), \
    NACRE_P(0.254358, 0.248465), \
    NACRE_P(0.218122, -0.622384), \
    NACRE_P(0.491285, -0.044256), \
    NACRE_P(-0.319958, -0.028281), \
    NACRE_P(0.823768, 0.522097), \
    NACRE_P(-0.589159, 0.638606), \
    NACRE_P(0.899912, 0.179349), \
    NACRE_P(0.324606, 0.815411), \
    NACRE_P(-0.093066, 0.272915), \
    NACRE_P(-0.155565, 0.811976), \
    NACRE_P(0.402105, 0.516379), \
    NACRE_P(-0.299620, -0.656100), \
    NACRE_P(-0.676765, -0.021745), \
    NACRE_P(-0.969519, 0.245017), \
    NACRE_P(0.703096, -0.263059), \
    NACRE_P(0.115805, -0.243144), \
    NACRE_P(-0.787155, -0.265381), \
    NACRE_P(-0.311285, -0.917741), \
    NACRE_P(0.470730, -0.625497), \
    NACRE_P(-0.567067, -0.568221), \
    NACRE_P(0.748246, -0.037414), \
    NACRE_P(-0.317403, -0.292423), \
    NACRE_P(0.289540, 0.019604), \
    NACRE_P(-0.327439, 0.699549), \
    NACRE_P(-0.741880, 0.307975), \
    NACRE_P(0.216638, -0.841814), \
    NACRE_P(-0.067907, -0.643632), \
    NACRE_P(0.612764, 0.550941), \
    NACRE_P(0.864031, -0.432582), \
    NACRE_P(-0.115210, -0.242295), \
    NACRE_P(0.575764, -0.442873), \
    NACRE_P(0.026113, 0.743806), \
    NACRE_P(-0.481539, 0.070457), \
    NACRE_P(-0.273399, 0.179860), \
    NACRE_P(0.776852, 0.334723), \
    NACRE_P(0.142366, -0.440530), \
    NACRE_P(-0.056332, 0.452478), \
    NACRE_P(-0.785462, 0.128925), \
    NACRE_P(0.282088, -0.162137), \
    NACRE_P(-0.356227, -0.468838), \
    NACRE_P(-0.451548, 0.478197), \
    NACRE_P(0.099509, 0.146048), \
    NACRE_P(0.100290, 0.354953), \
    NACRE_P(-0.665996, -0.708685), \
    NACRE_P(0.413520, 0.331097), \
    NACRE_P(0.733584, 0.140912)

#endif
