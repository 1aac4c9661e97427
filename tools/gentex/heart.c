/* heart: the talk's two-layer example. The membrane's vessels and fat are shared by its base
 * map and its normal map, so the bumps sit on the painted vessels. */
#include "gentex.h"

/* The built-in heart and sphere wrap u once around and run v from pole to pole, so on them one
 * unit of u is twice as long as one unit of v. The heart's textures are drawn for that: their
 * noise has twice the periods along u (features come out round on the mesh), and the membrane's
 * maps are twice as wide as tall, so texels are square on the surface. */
enum { HEART_ASPECT = 2 };

static double hfbm(double u, double v, int period, int octaves, double gain, uint32_t seed)
{
    return fbm_xy(u, v, HEART_ASPECT * period, period, octaves, gain, seed);
}

/* Distance to the zero set of hfbm(), in units of v. */
static double hzero(double u, double v, int period, int octaves, double gain, uint32_t seed)
{
    return fbm_zero_dist_xy(u, v, HEART_ASPECT * period, period, HEART_ASPECT, octaves, gain, seed);
}

static double hvnoise(double u, double v, int period, uint32_t seed)
{
    return vnoise(u * HEART_ASPECT * period, v * period, HEART_ASPECT * period, period, seed);
}

typedef struct heart_fields {
    double tissue;  /* 0..1 mottling of the translucent tissue */
    double vessel1; /* large vessels, 0..1 */
    double vessel2; /* medium vessels */
    double capill;  /* capillaries */
    double fat;     /* fat along the large vessels, 0..1 */
    double lobule;  /* rounded fat lobules, 0 between them .. 1 at their centres */
    double venous;  /* 0 arterial red .. 1 venous purple */
    double near1;   /* 1 on a large vessel's axis, falling to 0 a little beyond its wall */
} heart_fields;

/* Widths below are half widths in units of v (the membrane maps have 512 texels per unit). */
static heart_fields heart_eval(double u, double v)
{
    heart_fields f;
    double wu = u + 0.0175 * hfbm(u, v, 3, 4, 0.5, 11);
    double wv = v + 0.035 * hfbm(u, v, 3, 4, 0.5, 12);
    /* Two families of large vessels; the second is masked off in places, so its vessels end
     * on the first like branches. */
    double d1 = hzero(wu, wv, 2, 3, 0.45, 13), d1b = hzero(wu, wv, 2, 3, 0.45, 24);
    double mask1b = smoothstep(-0.1, 0.2, hfbm(u, v, 2, 2, 0.5, 25));
    double width1 = 0.0045 + 0.0055 * hvnoise(u, v, 5, 14);
    f.vessel1 = maxd(line_of(d1, width1), line_of(d1b, 0.8 * width1) * mask1b);
    f.near1 = maxd(line_of(d1, 0.012), line_of(d1b, 0.010) * mask1b);
    double fatband = maxd(line_of(d1, 0.035), line_of(d1b, 0.028) * mask1b);
    f.vessel2 = maxd(line_of(hzero(wu, wv, 5, 3, 0.5, 15), 0.0036) * smoothstep(-0.35, 0.15, hfbm(u, v, 2, 2, 0.5, 16)),
                     line_of(hzero(wu, wv, 4, 3, 0.5, 26), 0.0032) * smoothstep(0.0, 0.3, hfbm(u, v, 3, 2, 0.5, 27)));
    f.capill = line_of(hzero(wu, wv, 12, 2, 0.5, 17), 0.0016) * smoothstep(0.3, 0.8, hvnoise(u, v, 6, 18));
    /* Fat hugs the large vessels in some stretches, as lumps. */
    cell lob = worley(wu * HEART_ASPECT * 22, wv * 22, HEART_ASPECT * 22, 22, 0.7, 19);
    double t = lob.f1 / (lob.f1 + lob.f2); /* 0 at a lobule's centre, 0.5 on its edge */
    f.lobule = 1.0 - 4.0 * t * t;
    double stretch = smoothstep(-0.2, 0.2, hfbm(u, v, 3, 2, 0.5, 20));
    f.fat = smoothstep(0.3, 0.6, fatband * stretch * (0.75 + 0.35 * f.lobule));
    f.tissue = clamp01(hfbm(u, v, 6, 5, 0.55, 21) * 0.6 + 0.5);
    f.venous = smoothstep(-0.2, 0.2, hfbm(u, v, 2, 2, 0.5, 22));
    return f;
}

int gen_heart_membrane(image *img)
{
    const rgb tissue_a = {0.80, 0.42, 0.44}, tissue_b = {0.92, 0.62, 0.62};
    const rgb artery = {0.60, 0.06, 0.10}, vein = {0.34, 0.09, 0.26};
    const rgb capcol = {0.80, 0.28, 0.34}, fatcol = {0.97, 0.86, 0.58};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            heart_fields f = heart_eval(u, v);
            double speck = hvnoise(u, v, 96, 23);
            rgb c = mixc(tissue_a, tissue_b, f.tissue);
            c = scalec(c, 0.94 + 0.08 * speck);
            c = mixc(c, capcol, 0.4 * f.capill);
            c = mixc(c, scalec(fatcol, 0.9 + 0.1 * f.lobule), f.fat);
            rgb vcol = mixc(artery, vein, f.venous);
            c = mixc(c, mixc(vcol, capcol, 0.25), 0.85 * f.vessel2);
            c = mixc(c, vcol, f.vessel1);
            /* Mostly clear tissue; vessels and fat are opaque enough to hide the muscle. */
            double a = 0.06 + 0.12 * f.tissue + 0.03 * speck;
            a = maxd(a, 0.45 * f.capill);
            a = maxd(a, 0.85 * f.vessel2);
            a = maxd(a, 0.96 * f.fat);
            a = maxd(a, f.vessel1);
            put_rgba(img, x, y, c, a);
        }
    }
    return 0;
}

static double heart_membrane_height(double u, double v)
{
    heart_fields f = heart_eval(u, v);
    /* Fine wrinkles: ridges of noise stretched along u, warped so they meander. */
    double wu = u + 0.025 * hfbm(u, v, 4, 2, 0.5, 31);
    double wrinkle = 1.0 - fabs(gnoise(wu * 16, v * 40, 16, 40, 32));
    wrinkle = wrinkle * wrinkle * smoothstep(0.2, 0.8, hvnoise(u, v, 4, 33));
    double bumps = hfbm(u, v, 48, 3, 0.5, 34);
    double vessel = smoothstep(0.0, 1.0, f.near1);
    return 0.45 * vessel * vessel + 0.25 * f.vessel2 + 0.25 * f.fat * f.lobule + 0.16 * wrinkle + 0.08 * bumps;
}

int gen_heart_membrane_n(image *img) { return normal_map(img, heart_membrane_height, 2.0 * img->h / 512.0); }

/* Muscle fibres run along a diagonal. With x = HEART_ASPECT * u = 2u (square units on the mesh),
 * noise in rotated coordinates a = K*(2x+y) (across the fibres) and b = M*(-x+2y) (along them)
 * is still periodic over the unit square when its lattice periods divide the steps of a and b
 * for a step of one in u or v: 4K and K for a, 2M for b. */
enum { MUSCLE_K = 24, MUSCLE_M = 2, MUSCLE_FASCICLE = 6 }; /* fascicles six fibres across */

typedef struct muscle_fields {
    double fibre;    /* -1..1 across one fibre */
    double shade;    /* per fibre brightness, 0..1 */
    double septum;   /* 1 on the connective tissue between fascicles */
    double fascicle; /* 0 at a fascicle's edge .. 1 inside */
    double bundle;   /* per fascicle brightness, 0..1 */
    double blotch;   /* large-scale colour variation */
} muscle_fields;

static muscle_fields muscle_eval(double u, double v)
{
    muscle_fields f;
    double warp = 1.8 * hfbm(u, v, 3, 3, 0.5, 41) + 0.35 * hfbm(u, v, 12, 2, 0.5, 45);
    double x = HEART_ASPECT * u;
    double a = MUSCLE_K * (2.0 * x + v) + warp;
    double b = MUSCLE_M * (-x + 2.0 * v);
    f.fibre = wave(a);
    f.shade = vnoise(a, b * 8.0, MUSCLE_K, MUSCLE_M * 8, 42);
    /* Fascicles: the zero set of a slow wave across the fibres puts a septum every
     * MUSCLE_FASCICLE fibres; noise in (a, b) makes the septa wander, merge and split. */
    double c = a / (2.0 * MUSCLE_FASCICLE);
    c += 0.2 * gnoise(c * 2.0, b, MUSCLE_K / MUSCLE_FASCICLE, MUSCLE_M, 43);
    double s = wave(c);
    f.septum = line_of(s, 0.45);
    f.fascicle = smoothstep(0.0, 0.9, fabs(s));
    /* Each bundle a little lighter or darker; the index wraps with the steps of 2c. */
    f.bundle = hash01(hash3(wrapi((int32_t)floor(2.0 * c), MUSCLE_K / MUSCLE_FASCICLE), 0, 46), 1);
    f.blotch = hfbm(u, v, 3, 3, 0.5, 44) * 0.5 + 0.5;
    return f;
}

int gen_heart_muscle(image *img)
{
    const rgb gap = {0.28, 0.03, 0.05}, red_a = {0.50, 0.06, 0.08}, red_b = {0.70, 0.15, 0.14};
    const rgb septcol = {0.58, 0.22, 0.22};
    for (int y = 0; y < img->h; y++) {
        for (int x = 0; x < img->w; x++) {
            double u = pu(img, x), v = pv(img, y);
            muscle_fields f = muscle_eval(u, v);
            double ridge = 0.5 + 0.5 * f.fibre;
            rgb c = mixc(red_a, red_b, 0.4 * f.shade + 0.3 * f.blotch + 0.3 * f.bundle);
            c = mixc(gap, c, 0.35 + 0.65 * smoothstep(0.0, 0.6, ridge));
            c = mixc(c, septcol, 0.5 * f.septum);
            c = scalec(c, 0.8 + 0.35 * f.blotch);
            put_rgba(img, x, y, c, 1.0);
        }
    }
    return 0;
}

static double heart_muscle_height(double u, double v)
{
    muscle_fields f = muscle_eval(u, v);
    /* Fascicle domes only: single fibres are finer than this 256-texel map can hold. */
    return f.fascicle * (0.8 + 0.2 * f.bundle) + 0.1 * f.blotch;
}

int gen_heart_muscle_n(image *img) { return normal_map(img, heart_muscle_height, 1.2 * img->w / 256.0); }
