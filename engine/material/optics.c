/* Layers from optical coefficients (nacre/optics.h; docs/physics.md, section 9): the two-flux
 * slab, the adding equation, the interface, Burley's profile and its Gaussian fit, and what a
 * gap with a scattering medium derives from them. Here, below the parameters, so that the light
 * radii (nacre_material_light_radii), the summary, the GPU blocks and the CPU reference all
 * read one derivation. */
#include "nacre/optics.h"

#include <math.h>
#include <pthread.h>
#include <string.h>

nacre_slab nacre_optics_km_slab(double sigma_a, double sigma_s, double g, double d)
{
    nacre_slab s = {0, 1, 0};
    if (!(d > 0)) return s;
    const double K = 2 * fmax(sigma_a, 0), S = fmax(sigma_s, 0) * (1 - g);
    /* No scattering (or so little that a = 1 + K/S would overflow): the diffuse flux is only
     * absorbed. The 1e-9 keeps a^2 finite; the R it drops is below 1e-9. */
    if (!(S > 1e-9 * K) || !(S > 0)) {
        s.log_T = -K * d;
        s.T = exp(s.log_T);
        return s;
    }
    const double q = K / S, a = 1 + q, b = sqrt(q * (2 + q)); /* sqrt(a^2 - 1) without cancelling */
    const double x = b * S * d;
    if (x <= 1) {
        /* sinh x / b = S d sinh(x) / x: finite as b -> 0 (no absorption: R = Sd / (1 + Sd)). */
        const double sinhc = x < 1e-4 ? 1 + x * x / 6 : sinh(x) / x;
        const double sh = S * d * sinhc, den = a * sh + cosh(x);
        s.R = sh / den;
        s.T = 1 / den;
        s.log_T = -log(den);
    } else {
        /* a sinh x + b cosh x = e^x / 2 ((a + b) - (a - b) e^-2x): no overflow at any depth. */
        const double e = exp(-2 * x), den = (a + b) - (a - b) * e;
        s.R = (1 - e) / den;
        s.log_T = log(2 * b) - x - log(den);
        s.T = exp(s.log_T);
    }
    return s;
}

double nacre_optics_add(nacre_slab top, double R_below)
{
    return top.R + top.T * top.T * R_below / (1 - top.R * R_below);
}

double nacre_optics_fresnel(double c, double n)
{
    c = fmin(fmax(c, 0.0), 1.0);
    const double g = sqrt(fmax(n * n - 1 + c * c, 0.0));
    const double a = (g - c) / fmax(g + c, 1e-7), b = (c * (g + c) - 1) / (c * (g - c) + 1);
    return 0.5 * a * a * (1 + b * b);
}

double nacre_optics_diffuse_fresnel(double n)
{
    /* 2 int_0^1 F(mu) mu dmu, midpoint rule: F is smooth in mu, 4000 steps hold it to 1e-7. */
    const int steps = 4000;
    double sum = 0;
    for (int i = 0; i < steps; ++i) {
        const double mu = (i + 0.5) / steps;
        sum += nacre_optics_fresnel(mu, n) * mu;
    }
    return 2 * sum / steps;
}

double nacre_optics_internal_reflectance(double n)
{
    return n > 1 ? 1 - (1 - nacre_optics_diffuse_fresnel(n)) / (n * n) : 0;
}

double nacre_optics_interface(double R, double n, double cos_v, double cos_l)
{
    if (!(n > 1)) return R;
    const double ri = nacre_optics_internal_reflectance(n);
    return (1 - nacre_optics_fresnel(cos_v, n)) * (1 - nacre_optics_fresnel(cos_l, n)) * R / (n * n * (1 - ri * R));
}

double nacre_optics_burley(double r, double d)
{
    const double s = 1 / d;
    return s * (exp(-s * r) + exp(-s * r / 3)) / (8 * 3.14159265358979323846 * r);
}

double nacre_optics_burley_shape(double mfp, double albedo)
{
    const double t = fabs(albedo - 0.8);
    return mfp / (1.85 - albedo + 7 * t * t * t);
}

/* ------------------------------------------------------------------ the Gaussian fit */

/* Solves the n x n system A x = b in place (partial pivoting); false when singular. */
static bool solve(int n, double A[][NACRE_OPTICS_GAUSSIANS + 1], double *b)
{
    for (int i = 0; i < n; ++i) {
        int p = i;
        for (int r = i + 1; r < n; ++r)
            if (fabs(A[r][i]) > fabs(A[p][i])) p = r;
        if (!(fabs(A[p][i]) > 1e-300)) return false;
        for (int c = 0; c < n; ++c) {
            double t = A[i][c];
            A[i][c] = A[p][c], A[p][c] = t;
        }
        double t = b[i];
        b[i] = b[p], b[p] = t;
        for (int r = i + 1; r < n; ++r) {
            const double f = A[r][i] / A[i][i];
            for (int c = i; c < n; ++c) A[r][c] -= f * A[i][c];
            b[r] -= f * b[i];
        }
    }
    for (int i = n - 1; i >= 0; --i) {
        for (int c = i + 1; c < n; ++c) b[i] -= A[i][c] * b[c];
        b[i] /= A[i][i];
    }
    return true;
}

enum { FIT_SAMPLES = 1200 };
static const double FIT_X_MAX = 60; /* in units of d: the profile's tail is e^-20 there */

/* The profile's radial density (over r, integrating to 1) at x = r / d, and a Gaussian's of
 * per-axis variance v. */
static double profile_radial(double x) { return 0.25 * (exp(-x) + exp(-x / 3)); }
static double gauss_radial(double x, double v) { return x / v * exp(-x * x / (2 * v)); }

static nacre_gaussian_fit fitted;

/* Least squares on the radial density, the weights summing to 1 (a Lagrange multiplier) and
 * none negative (a negative one leaves the set and the rest are solved again). The variances
 * are fixed, a factor 2 apart, spanning the profile's near peak to its e^(-r/3d) tail. */
static void fit_once(void)
{
    nacre_gaussian_fit f = {.count = NACRE_OPTICS_GAUSSIANS};
    bool active[NACRE_OPTICS_GAUSSIANS];
    for (int i = 0; i < f.count; ++i) f.variance[i] = 0.001 * pow(2.0, i), active[i] = true;
    const double dx = FIT_X_MAX / FIT_SAMPLES;
    for (int round = 0; round < NACRE_OPTICS_GAUSSIANS; ++round) {
        int idx[NACRE_OPTICS_GAUSSIANS], n = 0;
        for (int i = 0; i < f.count; ++i)
            if (active[i]) idx[n++] = i;
        double A[NACRE_OPTICS_GAUSSIANS + 1][NACRE_OPTICS_GAUSSIANS + 1] = {{0}}, b[NACRE_OPTICS_GAUSSIANS + 1] = {0};
        for (int s = 0; s < FIT_SAMPLES; ++s) {
            const double x = (s + 0.5) * dx, p = profile_radial(x);
            double gv[NACRE_OPTICS_GAUSSIANS];
            for (int i = 0; i < n; ++i) gv[i] = gauss_radial(x, f.variance[idx[i]]);
            for (int i = 0; i < n; ++i) {
                for (int j = 0; j < n; ++j) A[i][j] += gv[i] * gv[j] * dx;
                b[i] += gv[i] * p * dx;
            }
        }
        for (int i = 0; i < n; ++i) A[i][n] = A[n][i] = 1;
        b[n] = 1;
        if (!solve(n + 1, A, b)) break;
        memset(f.weight, 0, sizeof f.weight);
        bool negative = false;
        for (int i = 0; i < n; ++i) {
            f.weight[idx[i]] = b[i];
            if (b[i] < 0) active[idx[i]] = false, negative = true;
        }
        if (!negative) break;
    }
    fitted = f;
}

void nacre_optics_burley_fit(nacre_gaussian_fit *out)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, fit_once);
    *out = fitted;
}

/* ------------------------------------------------------------------ a material's gaps */

void nacre_material_gap_optics(const nacre_material *m, int k, nacre_gap_optics *out)
{
    memset(out, 0, sizeof *out);
    if (!m || k < 1 || k >= m->layer_count) return;
    const nacre_layer *l = &m->layers[k];
    const double d = l->depth_m;
    if (!(d > 0) || !(l->sigma_s[0] > 0 || l->sigma_s[1] > 0 || l->sigma_s[2] > 0)) return;
    out->derived = true;
    nacre_gaussian_fit fit;
    nacre_optics_burley_fit(&fit);
    double var = 0; /* the fitted sum's per-axis variance, in units of d^2 */
    for (int i = 0; i < fit.count; ++i) var += fit.weight[i] * fit.variance[i];
    const double g = l->scatter_g;
    for (int c = 0; c < 3; ++c) {
        const double sa = l->sigma_a[c], S = (double)l->sigma_s[c] * (1 - g);
        out->slab[c] = nacre_optics_km_slab(sa, l->sigma_s[c], g, d);
        out->absorption[c] = -out->slab[c].log_T / d;
        out->glow[c] = out->slab[c].R;
        if (!(out->slab[c].R > 0)) continue; /* a channel that does not scatter does not spread */
        const double q = 2 * sa / S;
        out->albedo[c] = 1 / (1 + q + sqrt(q * (2 + q))); /* a - b = 1 / (a + b) */
        out->mfp_m[c] = 1 / (sa + S);
        out->profile_d_m[c] = nacre_optics_burley_shape(out->mfp_m[c], out->albedo[c]);
        /* The profile is a half-space's; a gap thinner than its spread cannot carry light
         * sideways much farther than its own depth. */
        const double sigma = fmin(sqrt(var) * out->profile_d_m[c], d);
        out->light_radius_m[c] = 2 * sigma; /* the propagation's radius is 2 sigma (docs/materials.md) */
    }
}

bool nacre_material_stack_albedo(const nacre_material *m, double out[3])
{
    out[0] = out[1] = out[2] = 0;
    if (!m || m->layer_count < 1) return false;
    for (int k = 0; k < m->layer_count; ++k)
        if (m->layers[k].base_source != NACRE_SOURCE_CONSTANT || m->layers[k].opacity_source != NACRE_SOURCE_CONSTANT)
            return false;
    double R[3] = {0, 0, 0};
    for (int k = m->layer_count - 1; k >= 0; --k) {
        const nacre_layer *l = &m->layers[k];
        nacre_gap_optics gap;
        nacre_material_gap_optics(m, k, &gap);
        for (int c = 0; c < 3; ++c) {
            const double a = l->opacity, t = (1 - a) * sqrt((double)l->tint[c]);
            R[c] = nacre_optics_add((nacre_slab){a * l->base_color[c] * l->base_factor[c], t, log(t)}, R[c]);
            if (k == 0) continue;
            nacre_slab s = gap.derived ? gap.slab[c] : nacre_optics_km_slab(l->sigma_a[c], 0, 0, l->depth_m);
            R[c] = nacre_optics_add(s, R[c]);
        }
    }
    for (int c = 0; c < 3; ++c) out[c] = nacre_optics_interface(R[c], m->ior, 1, 1);
    return true;
}
