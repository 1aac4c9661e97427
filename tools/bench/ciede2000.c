/* CIEDE2000 colour difference (CIE 142-2001), written from Sharma, Wu and Dalal, "The CIEDE2000
 * color-difference formula: implementation notes, supplementary test data, and mathematical
 * observations", Color Research and Application 30(1), 2005, equations (1)-(22), with kL = kC =
 * kH = 1; and sRGB to CIELAB (IEC 61966-2-1 primaries, D65 white) for display-referred pixels.
 * tests/test_bench_metrics.c holds it to that paper's Table 1. */
#include <math.h>

#include "bench.h"

static const double PI = 3.14159265358979323846;

static double deg(double rad) { return rad * 180 / PI; }
static double rad(double d) { return d * PI / 180; }

/* Hue angle in degrees in [0, 360); 0 where a and b are both 0 (the paper's convention). */
static double hue(double b, double a)
{
    if (a == 0 && b == 0) return 0;
    double h = deg(atan2(b, a));
    return h < 0 ? h + 360 : h;
}

double bench_ciede2000(const double lab1[3], const double lab2[3])
{
    const double L1 = lab1[0], a1 = lab1[1], b1 = lab1[2], L2 = lab2[0], a2 = lab2[1], b2 = lab2[2];
    /* (2)-(7): a' rescaled by G so that neutral colours keep their chroma near zero. */
    const double C1 = hypot(a1, b1), C2 = hypot(a2, b2), Cm = 0.5 * (C1 + C2);
    const double Cm7 = pow(Cm, 7), G = 0.5 * (1 - sqrt(Cm7 / (Cm7 + pow(25, 7))));
    const double a1p = (1 + G) * a1, a2p = (1 + G) * a2;
    const double C1p = hypot(a1p, b1), C2p = hypot(a2p, b2);
    const double h1p = hue(b1, a1p), h2p = hue(b2, a2p);
    /* (8)-(12) */
    const double dLp = L2 - L1, dCp = C2p - C1p;
    double dhp = 0;
    if (C1p * C2p != 0) {
        dhp = h2p - h1p;
        if (dhp > 180) dhp -= 360;
        else if (dhp < -180) dhp += 360;
    }
    const double dHp = 2 * sqrt(C1p * C2p) * sin(rad(dhp / 2));
    /* (13)-(22) */
    const double Lpm = 0.5 * (L1 + L2), Cpm = 0.5 * (C1p + C2p);
    double hpm = h1p + h2p;
    if (C1p * C2p != 0) {
        if (fabs(h1p - h2p) <= 180) hpm = 0.5 * (h1p + h2p);
        else hpm = h1p + h2p < 360 ? 0.5 * (h1p + h2p + 360) : 0.5 * (h1p + h2p - 360);
    }
    const double T = 1 - 0.17 * cos(rad(hpm - 30)) + 0.24 * cos(rad(2 * hpm)) + 0.32 * cos(rad(3 * hpm + 6)) -
                     0.20 * cos(rad(4 * hpm - 63));
    const double dtheta = 30 * exp(-((hpm - 275) / 25) * ((hpm - 275) / 25));
    const double Cpm7 = pow(Cpm, 7), RC = 2 * sqrt(Cpm7 / (Cpm7 + pow(25, 7)));
    const double L50 = (Lpm - 50) * (Lpm - 50), SL = 1 + 0.015 * L50 / sqrt(20 + L50);
    const double SC = 1 + 0.045 * Cpm, SH = 1 + 0.015 * Cpm * T, RT = -sin(rad(2 * dtheta)) * RC;
    const double l = dLp / SL, c = dCp / SC, h = dHp / SH;
    return sqrt(l * l + c * c + h * h + RT * c * h);
}

/* CIE 1976 L*a*b* of a display-referred linear sRGB colour (in [0, 1]), D65 white. */
void bench_linear_srgb_to_lab(const double rgb[3], double lab[3])
{
    static const double M[3][3] = {{0.4124564, 0.3575761, 0.1804375},
                                   {0.2126729, 0.7151522, 0.0721750},
                                   {0.0193339, 0.1191920, 0.9503041}};
    static const double WHITE[3] = {0.95047, 1.0, 1.08883};
    double f[3];
    for (int i = 0; i < 3; ++i) {
        double t = (M[i][0] * rgb[0] + M[i][1] * rgb[1] + M[i][2] * rgb[2]) / WHITE[i];
        /* (6/29)^3 and the linear segment below it. */
        f[i] = t > 216.0 / 24389 ? cbrt(t) : (24389.0 / 27 * t + 16) / 116;
    }
    lab[0] = 116 * f[1] - 16, lab[1] = 500 * (f[0] - f[1]), lab[2] = 200 * (f[1] - f[2]);
}
