/* The two-flux slab of nacre/optics.h against transport: a Monte Carlo random walk in the same
 * slab (Henyey-Greenstein phase function at the medium's g, its sigma_a and sigma_s, an
 * index-matched top, a black floor), lit by diffuse light from above, the fraction that leaves
 * the top (R) and the bottom (T). A solution that knows nothing of K and S: what the module's
 * mapping K = 2 sigma_a, S = sigma_s (1 - g) gives up against the medium itself
 * (docs/physics.md section 13.3). Held, for the sample materials' media and section 12.1's slab:
 *  - the module's R above transport's, by less than 17% (4% to 15% measured: two-flux theory
 *    returns too much of the light, most at low albedo);
 *  - its T below transport's (by 3% to 70% measured);
 *  - van Gemert and Star's mapping, S = 3/4 sigma_s (1 - g) - 1/4 sigma_a, within 7% of
 *    transport's R on the thick media (diffusion theory's flux), and more than 10% low on 0.1 mm
 *    of epidermis (optical depth about 2): one reason the module keeps its own (section 13.3). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "nacre/optics.h"
#include "testlib.h"

enum { PHOTONS = 200000 };

static uint64_t g_state = 0x9E3779B97F4A7C15ull;
static double uniform(void)
{
    g_state ^= g_state << 13, g_state ^= g_state >> 7, g_state ^= g_state << 17;
    return ((double)(g_state >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

/* The cosine of the scattering angle, Henyey-Greenstein of anisotropy g (sampled exactly). */
static double hg_cos(double g)
{
    const double u = uniform();
    if (fabs(g) < 1e-6) return 1 - 2 * u;
    const double s = (1 - g * g) / (1 - g + 2 * g * u);
    return (1 + g * g - s * s) / (2 * g);
}

/* Only the depth and the direction's cosine to the normal matter to R and T. Weights carry the
 * single-scattering albedo; Russian roulette ends the faint ones without bias. */
static void walk(double sa, double ss, double g, double d, double *R, double *T)
{
    const double st = sa + ss, albedo = ss / st;
    double r = 0, t = 0;
    for (int i = 0; i < PHOTONS; ++i) {
        double mu = sqrt(uniform()), z = 0, w = 1; /* diffuse: cosine-weighted, going down */
        for (;;) {
            z += mu * (-log(uniform()) / st);
            if (z < 0) {
                r += w;
                break;
            }
            if (z > d) {
                t += w;
                break;
            }
            w *= albedo;
            if (w < 1e-3) {
                if (uniform() >= 0.1) break;
                w *= 10;
            }
            const double c = hg_cos(g), phi = 2 * 3.14159265358979323846 * uniform();
            mu = mu * c + sqrt(fmax(0, 1 - mu * mu)) * sqrt(fmax(0, 1 - c * c)) * cos(phi);
        }
    }
    *R = r / PHOTONS, *T = t / PHOTONS;
}

/* Kubelka-Munk's R with van Gemert and Star's S, for the comparison (not the module's). */
static double km_vgs_R(double sa, double ss, double g, double d)
{
    const double K = 2 * sa, S = 0.75 * ss * (1 - g) - 0.25 * sa;
    const double a = 1 + K / S, b = sqrt(a * a - 1), x = b * S * d;
    return sinh(x) / (a * sinh(x) + b * cosh(x));
}

static void test_slabs(void)
{
    static const struct {
        const char *name;
        double sa[3], ss[3], g, d_mm;
        bool thick; /* diffusive: many transport lengths deep */
    } media[] = {
        {"heart: myocardium 3 mm", {0.0354, 0.290, 0.511}, {13.5, 16.7, 21.6}, 0.9, 3.0, true},
        {"skin: epidermis 0.1 mm", {0.443, 0.789, 1.62}, {15.9, 20.1, 26.7}, 0.8, 0.1, false},
        {"skin: dermis 1.1 mm", {0.0323, 0.168, 0.316}, {15.9, 20.1, 26.7}, 0.8, 1.1, true},
        {"section 12.1's slab, 2 mm", {0.05, 0.05, 0.05}, {25, 25, 25}, 0.8, 2.0, true},
    };
    for (size_t m = 0; m < sizeof media / sizeof media[0]; ++m)
        for (int c = 0; c < 3; ++c) {
            /* per mm in the table, per metre in the module */
            const double sa = media[m].sa[c], ss = media[m].ss[c], g = media[m].g, d = media[m].d_mm;
            double R, T;
            walk(sa, ss, g, d, &R, &T);
            const nacre_slab s = nacre_optics_km_slab(sa * 1e3, ss * 1e3, g, d * 1e-3);
            const double vgs = km_vgs_R(sa, ss, g, d);
            printf("  %-26s %c  transport R %.4f T %.4f | module R %.4f (%+.1f%%) T %.4f (%+.1f%%) | "
                   "van Gemert-Star R %.4f (%+.1f%%)\n",
                   media[m].name, "RGB"[c], R, T, s.R, 100 * (s.R / R - 1), s.T, 100 * (s.T / T - 1), vgs,
                   100 * (vgs / R - 1));
            /* Monte Carlo's own noise on R: at most 0.4% of R here (200000 walks). */
            CHECK_MSG(s.R > R && s.R < 1.17 * R, "%s %c: module R %.4f, transport %.4f", media[m].name, "RGB"[c], s.R, R);
            CHECK_MSG(s.T < T, "%s %c: module T %.4f, transport %.4f", media[m].name, "RGB"[c], s.T, T);
            if (media[m].thick)
                CHECK_MSG(fabs(vgs / R - 1) < 0.07, "%s %c: van Gemert-Star R %.4f, transport %.4f", media[m].name,
                          "RGB"[c], vgs, R);
            else
                CHECK_MSG(vgs < 0.9 * R, "%s %c: van Gemert-Star R %.4f, transport %.4f", media[m].name, "RGB"[c], vgs, R);
            if (m == 3) break; /* grey */
        }
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_optics_transport");
    NT_RUN(test_slabs);
    return nt_finish("test_optics_transport");
}
