/* Layers from optical coefficients (nacre/optics.h, engine/material/optics.c), each formula
 * against a solution found another way:
 *  - the Kubelka-Munk slab against the two-flux equations integrated numerically (RK4, small
 *    steps, from the slab's bottom up), over absorbing, scattering and forward-scattering media;
 *  - its limits (depth 0, kilometres, no scattering, no absorption, the branch points) finite
 *    and equal to their closed forms;
 *  - the adding equation down a stack, and the interface closing it, against fluxes bounced
 *    between the slabs until nothing is left (a brute-force series);
 *  - r_e against the hemisphere integrated in angle, and known values;
 *  - Burley's profile against its integral and second moment over the plane, and its fitted sum
 *    of Gaussians against the profile (weight, variance, the density's L1 error, the CDF);
 *  - a material: what a scattering gap derives (glow, absorption, light radius) reaching the
 *    GPU blocks; a material without sigma_s giving the same blocks and spec constants byte for
 *    byte; the file's keys (per unit, per metre stored), the summary, the refusal of sigma_s
 *    with a hand-set glow. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/mesh.h"
#include "nacre/optics.h"
#include "params.h"
#include "testlib.h"

/* The two-flux equations, I down and J up, dI/dz = -(K + S) I + S J, dJ/dz = (K + S) J - S I,
 * integrated from z = d (I = 1, J = 0: nothing comes up from below) to z = 0 in n RK4 steps;
 * the equations are linear, so T = 1 / I(0) and R = J(0) / I(0). */
static void two_flux(double K, double S, double d, int n, double *R, double *T)
{
    double I = 1, J = 0, h = -d / n;
    for (int i = 0; i < n; ++i) {
        double k1i = -(K + S) * I + S * J, k1j = (K + S) * J - S * I;
        double I2 = I + 0.5 * h * k1i, J2 = J + 0.5 * h * k1j;
        double k2i = -(K + S) * I2 + S * J2, k2j = (K + S) * J2 - S * I2;
        double I3 = I + 0.5 * h * k2i, J3 = J + 0.5 * h * k2j;
        double k3i = -(K + S) * I3 + S * J3, k3j = (K + S) * J3 - S * I3;
        double I4 = I + h * k3i, J4 = J + h * k3j;
        double k4i = -(K + S) * I4 + S * J4, k4j = (K + S) * J4 - S * I4;
        I += h / 6 * (k1i + 2 * k2i + 2 * k3i + k4i);
        J += h / 6 * (k1j + 2 * k2j + 2 * k3j + k4j);
    }
    *R = J / I, *T = 1 / I;
}

static void test_km_ode(void)
{
    /* Per mm (the slab in metres below): tissue-like, pure scatterer, pure absorber-ish, thick. */
    static const double cases[][4] = {
        /* sigma_a, sigma_s, g, d (mm) */
        {0.1, 2.0, 0.0, 1.0},   {0.03, 30, 0.85, 2.0}, {1.0, 0.5, 0.0, 0.3}, {0.0, 5.0, 0.0, 1.0},
        {0.5, 1e-3, 0.0, 2.0},  {0.02, 25, 0.9, 5.0},  {0.2, 0.9, 0.3, 0.05}, {0.015, 0.15, 0, 3.0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const double *c = cases[i];
        const double sa = c[0] * 1e3, ss = c[1] * 1e3, g = c[2], d = c[3] * 1e-3;
        nacre_slab s = nacre_optics_km_slab(sa, ss, g, d);
        double R, T;
        two_flux(2 * sa, ss * (1 - g), d, 20000, &R, &T);
        printf("  KM %-28s R %.6f (ODE %.6f)  T %.6f (ODE %.6f)\n", "", s.R, R, s.T, T);
        CHECK_MSG(fabs(s.R - R) < 1e-7 && fabs(s.T - T) < 1e-7, "case %zu: R %.9g / %.9g, T %.9g / %.9g", i, s.R, R, s.T, T);
        CHECK_NEAR(s.log_T, log(T), 1e-6);
        CHECK(s.R >= 0 && s.T >= 0 && s.R + s.T <= 1 + 1e-12);
    }
}

static void test_km_limits(void)
{
    nacre_slab s = nacre_optics_km_slab(100, 1000, 0.5, 0);
    CHECK(s.R == 0 && s.T == 1 && s.log_T == 0);
    /* No scattering: only absorbed, the diffuse flux's exp(-2 sigma_a d). */
    s = nacre_optics_km_slab(300, 0, 0, 2e-3);
    CHECK(s.R == 0);
    CHECK_NEAR(s.T, exp(-2 * 300 * 2e-3), 1e-15);
    /* No absorption: R = Sd / (1 + Sd), T = 1 / (1 + Sd), across the branch at x = 1. */
    for (double Sd = 0.01; Sd < 1e4; Sd *= 3.7) {
        s = nacre_optics_km_slab(0, Sd / 1e-3, 0, 1e-3);
        CHECK_MSG(fabs(s.R - Sd / (1 + Sd)) < 1e-12 && fabs(s.T - 1 / (1 + Sd)) < 1e-12, "Sd %g: R %.12g T %.12g", Sd, s.R,
                  s.T);
    }
    /* Kilometres deep: the half-space's R = 1 / (a + b), T 0 with ln T finite. */
    const double sa = 50, ss = 2000, K = 2 * sa, a = 1 + K / ss, b = sqrt(a * a - 1);
    s = nacre_optics_km_slab(sa, ss, 0, 1e3);
    CHECK_NEAR(s.R, 1 / (a + b), 1e-14);
    CHECK(s.T == 0 && isfinite(s.log_T) && s.log_T < -1e5);
    /* The branches meet: x = b S d just below and above 1, and just around 1e-4. */
    for (int side = 0; side < 2; ++side) {
        const double x0 = side ? 1.0 : 1e-4, d = x0 / (b * ss);
        nacre_slab lo = nacre_optics_km_slab(sa, ss, 0, d * (1 - 1e-12)), hi = nacre_optics_km_slab(sa, ss, 0, d * (1 + 1e-12));
        CHECK_MSG(fabs(lo.R - hi.R) < 1e-10 && fabs(lo.T - hi.T) < 1e-10, "x = %g: R %.15g / %.15g", x0, lo.R, hi.R);
    }
    /* A sweep of every coefficient over 12 decades and depths from a nanometre to a kilometre:
     * finite, in [0, 1], energy kept or lost, never made. */
    int bad = 0;
    for (double A = 0; A < 1e7; A = A ? A * 10 : 1e-6)
        for (double Ss = 0; Ss < 1e7; Ss = Ss ? Ss * 10 : 1e-6)
            for (double d = 1e-9; d < 2e3; d *= 10)
                for (int gi = 0; gi < 3; ++gi) {
                    nacre_slab t = nacre_optics_km_slab(A, Ss, gi * 0.495, d);
                    if (!(t.R >= 0 && t.T >= 0 && t.R + t.T <= 1 + 1e-9 && isfinite(t.log_T))) bad++;
                }
    CHECK_MSG(bad == 0, "%d slabs non-finite or outside [0, 1]", bad);
}

/* Fluxes bounced between n slabs until nothing changes: down[i] and up[i] cross the interface
 * above slab i, 1 entering at the top, where r_top of the up flux is sent back down (the inside
 * of a dielectric boundary); returns the up flux at the top. */
static double brute_stack(const nacre_slab *s, int n, double r_top)
{
    double down[16] = {0}, up[17] = {0};
    for (int it = 0; it < 200000; ++it) {
        double change = 0;
        for (int i = 0; i < n; ++i) {
            double in_down = i == 0 ? 1 + r_top * up[0] : s[i - 1].T * down[i - 1] + s[i - 1].R * up[i];
            change = fmax(change, fabs(in_down - down[i]));
            down[i] = in_down;
        }
        for (int i = n - 1; i >= 0; --i) {
            double below = i + 1 < n ? up[i + 1] : 0;
            double u = s[i].R * down[i] + s[i].T * below;
            change = fmax(change, fabs(u - up[i]));
            up[i] = u;
        }
        if (change < 1e-15) break;
    }
    return up[0];
}

static void test_stack_series(void)
{
    srand(7);
    for (int trial = 0; trial < 20; ++trial) {
        int n = 2 + trial % 5;
        nacre_slab s[8];
        for (int i = 0; i < n; ++i) {
            double sa = 1e3 * rand() / RAND_MAX, ss = 5e3 * rand() / RAND_MAX, d = 2e-3 * rand() / RAND_MAX;
            s[i] = nacre_optics_km_slab(sa, ss, 0.8 * rand() / RAND_MAX, d);
        }
        double R = 0;
        for (int i = n - 1; i >= 0; --i) R = nacre_optics_add(s[i], R);
        /* Bouncing between the slabs with the flux entering at 1: the first pass of up[0] is the
         * reflectance when nothing is sent back down at the top. */
        double brute = brute_stack(s, n, 0);
        CHECK_MSG(fabs(R - brute) < 1e-9, "trial %d: adding %.12g, series %.12g", trial, R, brute);
        /* Closed by an interface of index 1.4 face on: the series with r_i of the up flux sent
         * back down from inside gives the flux under the boundary, R / (1 - r_i R) summed; the
         * boundary lets (1 - F0) in and out, and radiance leaving is 1 / n^2 of that inside. */
        const double nn = 1.4, F0 = nacre_optics_fresnel(1, nn), ri = 1 - (1 - nacre_optics_diffuse_fresnel(nn)) / (nn * nn);
        double want = (1 - F0) * (1 - F0) * brute_stack(s, n, ri) / (nn * nn);
        double got = nacre_optics_interface(R, nn, 1, 1);
        CHECK_MSG(fabs(got - want) < 1e-9, "trial %d: interface %.12g, series %.12g", trial, got, want);
    }
    CHECK(nacre_optics_interface(0.3, 1, 0.5, 0.5) == 0.3);
    CHECK(nacre_optics_interface(0.3, 0, 0.5, 0.5) == 0.3);
}

static void test_diffuse_fresnel(void)
{
    /* In angle instead of cosine (as test_phys integrates it), 20000 steps. */
    for (double n = 1.1; n < 3.01; n += 0.3) {
        double re = 0;
        const int steps = 20000;
        for (int i = 0; i < steps; ++i) {
            double t = (i + 0.5) / steps * 1.5707963267948966;
            re += nacre_optics_fresnel(cos(t), n) * 2 * cos(t) * sin(t) * (1.5707963267948966 / steps);
        }
        CHECK_MSG(fabs(nacre_optics_diffuse_fresnel(n) - re) < 2e-6, "n %g: r_e %.8f, in angle %.8f", n,
                  nacre_optics_diffuse_fresnel(n), re);
    }
    /* Known: glass (1.5) reflects 9.2% of diffuse light, and r_i = 0.596 (e.g. Walsh; the
     * classical integrating-sphere figures). */
    CHECK_NEAR(nacre_optics_diffuse_fresnel(1.5), 0.0918, 5e-4);
    CHECK_NEAR(1 - (1 - nacre_optics_diffuse_fresnel(1.5)) / 2.25, 0.596, 1e-3);
    CHECK_NEAR(nacre_optics_diffuse_fresnel(1.0), 0.0, 1e-12);
}

static void test_burley(void)
{
    /* The profile over the plane on a log grid in r (the 1/r near 0 is integrable: 2 pi r R). */
    const double d = 0.37e-3;
    double w = 0, m2 = 0;
    const int steps = 200000;
    const double lo = log(1e-9 * d), hi = log(200 * d);
    for (int i = 0; i < steps; ++i) {
        double u = lo + (i + 0.5) * (hi - lo) / steps, r = exp(u), dr = r * (hi - lo) / steps;
        double f = 2 * 3.14159265358979323846 * r * nacre_optics_burley(r, d) * dr;
        w += f, m2 += f * r * r;
    }
    printf("  Burley profile: weight %.7f, <r^2> %.5f d^2 (14 by its closed form)\n", w, m2 / (d * d));
    CHECK_NEAR(w, 1.0, 1e-6);
    CHECK_NEAR(m2 / (d * d), 14.0, 1e-4);

    nacre_gaussian_fit fit;
    nacre_optics_burley_fit(&fit);
    double wsum = 0, var = 0;
    for (int i = 0; i < fit.count; ++i) {
        CHECK(fit.weight[i] >= 0);
        wsum += fit.weight[i], var += fit.weight[i] * fit.variance[i];
    }
    /* The radial densities compared in units of d: the profile's (e^-x + e^(-x/3)) / 4, the
     * fit's sum of x / v e^(-x^2 / 2v); the profile here is nacre_optics_burley itself. */
    double l1 = 0, cdf_p = 0, cdf_f = 0, cdf_max = 0;
    const int n = 60000;
    const double dx = 80.0 / n;
    for (int i = 0; i < n; ++i) {
        double x = (i + 0.5) * dx, p = 2 * 3.14159265358979323846 * x * nacre_optics_burley(x, 1.0), f = 0;
        for (int j = 0; j < fit.count; ++j) f += fit.weight[j] * x / fit.variance[j] * exp(-x * x / (2 * fit.variance[j]));
        l1 += fabs(p - f) * dx;
        cdf_p += p * dx, cdf_f += f * dx;
        cdf_max = fmax(cdf_max, fabs(cdf_p - cdf_f));
    }
    printf("  Gaussian fit (%d): weight %.6f, per-axis variance %.4f d^2 (profile 7), L1 %.4f, CDF %.4f\n", fit.count, wsum,
           var, l1, cdf_max);
    CHECK_NEAR(wsum, 1.0, 1e-9);
    CHECK_MSG(fabs(var / 7.0 - 1) < 0.03, "the fit's variance %.4f d^2, the profile's 7", var);
    CHECK_MSG(l1 < 0.03, "the fit's radial density is %.4f off in L1", l1);
    CHECK_MSG(cdf_max < 0.01, "the fit's CDF is %.4f off", cdf_max);
    /* Christensen and Burley's shape at its ends. */
    CHECK_NEAR(nacre_optics_burley_shape(1.0, 0.8), 1 / 1.05, 1e-12);
    CHECK_NEAR(nacre_optics_burley_shape(2.0, 0.0), 2 / (1.85 + 7 * 0.512), 1e-12);
}

/* Two layers, the gap 1 mm, ambient 0: the default material. */
static nacre_material *two_layers(void)
{
    nacre_material *m = nacre_material_create_default(2);
    if (m) m->layers[1].depth_m = 1e-3, m->layers[1].opacity = 1;
    return m;
}

static void params_of(const nacre_material *m, nacre_params *p, uint32_t spec[NACRE_SC_COUNT])
{
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    if (nacre_mesh_create_builtin("plane", &mesh, &err) != NACRE_OK) {
        CHECK_MSG(0, "%s", err.message);
        memset(p, 0, sizeof *p);
        return;
    }
    int maps[3] = {-1, -1, -1};
    memset(p, 0, sizeof *p);
    nacre_params_init(p, m, mesh, maps, maps, maps, maps, 64);
    nacre_params_spec(p, m, 1, spec);
    nacre_mesh_destroy(mesh);
}

static void test_material_gap(void)
{
    nacre_material *m = two_layers(), *plain = two_layers();
    if (!m || !plain) {
        CHECK(0);
        goto done;
    }
    nacre_layer *l = &m->layers[1];
    const float sa[3] = {30, 170, 480}, ss[3] = {20000, 22000, 25000}; /* per metre: skin-like dermis, g 0.85 */
    memcpy(l->sigma_a, sa, sizeof sa), memcpy(l->sigma_s, ss, sizeof ss);
    l->scatter_g = 0.85f;
    nacre_error err = {0};
    CHECK_MSG(nacre_material_validate(m, &err) == NACRE_OK, "%s", err.message);
    nacre_gap_optics o;
    nacre_material_gap_optics(m, 1, &o);
    CHECK(o.derived);
    double r[3], R[3];
    nacre_material_light_radii(m, 1, r, R);
    nacre_params p;
    uint32_t spec[NACRE_SC_COUNT];
    params_of(m, &p, spec);
    for (int c = 0; c < 3; ++c) {
        nacre_slab s = nacre_optics_km_slab(sa[c], ss[c], 0.85f, (double)l->depth_m);
        printf("  derived channel %d: glow %.4f, T %.4f, radius %.4f mm, albedo %.3f\n", c, o.glow[c], o.slab[c].T,
               o.light_radius_m[c] * 1e3, o.albedo[c]);
        CHECK_NEAR(o.glow[c], s.R, 1e-12);
        CHECK_NEAR(exp(-o.absorption[c] * (double)l->depth_m), s.T, 1e-12);
        CHECK(o.light_radius_m[c] > 0 && o.light_radius_m[c] <= 2e-3);
        CHECK(r[c] == o.light_radius_m[c] && R[c] == o.light_radius_m[c]);
        CHECK(p.layers[1].glow[c] == o.glow[c] && p.layers[1].sigma_a[c] == o.absorption[c]);
        CHECK(p.layers[1].light_r[c] == o.light_radius_m[c]);
    }
    CHECK(p.gpu[1].glow.x == (float)o.glow[0] && p.gpu[1].sigma_a.z == (float)o.absorption[2]);
    CHECK(spec[NACRE_SC_ABSORPTION] == 1);
    /* Blue absorbs most, so it reflects least and spreads least. */
    CHECK(o.glow[0] > o.glow[1] && o.glow[1] > o.glow[2]);
    CHECK(o.light_radius_m[0] > o.light_radius_m[2]);

    /* A gap without sigma_s keeps the hand-authored rules byte for byte: g alone changes nothing,
     * nor does sigma_s = 0 on layer 0 or on a gap of depth 0. */
    nacre_material *g_only = two_layers();
    if (g_only) {
        g_only->layers[1].scatter_g = 0.9f;
        g_only->layers[0].sigma_s[0] = 0;
        nacre_params a, b;
        uint32_t sa_[NACRE_SC_COUNT], sb_[NACRE_SC_COUNT];
        params_of(plain, &a, sa_);
        params_of(g_only, &b, sb_);
        CHECK(memcmp(a.gpu, b.gpu, sizeof a.gpu) == 0 && memcmp(a.propagate, b.propagate, sizeof a.propagate) == 0);
        CHECK(memcmp(sa_, sb_, sizeof sa_) == 0);
        nacre_gap_optics none;
        nacre_material_gap_optics(g_only, 1, &none);
        CHECK(!none.derived);
        nacre_material_gap_optics(m, 0, &none);
        CHECK(!none.derived);
        nacre_material_destroy(g_only);
    }
    /* A hand-set glow beside sigma_s is refused, by layer. */
    l->glow[1] = 0.1f;
    CHECK(nacre_material_validate(m, &err) != NACRE_OK);
    CHECK_STR_CONTAINS(err.message, "layer 1 gives both sigma_s and glow");
done:
    nacre_material_destroy(m);
    nacre_material_destroy(plain);
}

static void test_file_and_summary(void)
{
    const char *path = "test_optics_material.json";
    FILE *f = fopen(path, "w");
    if (!f) {
        CHECK(0);
        return;
    }
    fputs("{ \"nacre\": 1, \"units\": \"mm\", \"ior\": 1.4, \"layers\": [\n"
          "  { \"base\": [0.9, 0.8, 0.8], \"opacity\": 0.1 },\n"
          "  { \"depth\": 2, \"sigma_a\": [0.03, 0.17, 0.48], \"sigma_s\": 20, \"g\": 0.85, \"base\": [0.8, 0.3, 0.3] } ] }\n",
          f);
    fclose(f);
    nacre_material *m = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_material_load(path, &m, &err) == NACRE_OK, "%s", err.message);
    if (m) {
        CHECK_NEAR(m->layers[1].sigma_s[1], 20000, 1e-2); /* per mm in the file, per metre stored */
        CHECK_NEAR(m->layers[1].scatter_g, 0.85, 1e-6);
        char buf[8192];
        nacre_material_summary(m, buf, sizeof buf);
        printf("%s", buf);
        CHECK_STR_CONTAINS(buf, "sigma_s 20 /mm");
        CHECK_STR_CONTAINS(buf, "gap medium (derived): reflectance (glow)");
        CHECK_STR_CONTAINS(buf, "stack albedo (two-flux, adding, interface, face on)");
        /* The viewer's line beside the coefficients: the derived gap's alone, the same as check's;
         * nothing for the outer layer, which has no gap. */
        char line[512], glow[64];
        nacre_gap_optics g1;
        nacre_material_gap_optics(m, 1, &g1);
        CHECK(nacre_material_gap_summary(m, 1, line, sizeof line) > 0);
        CHECK_STR_CONTAINS(buf, line);
        snprintf(glow, sizeof glow, "(glow) [%.4g %.4g %.4g]", g1.glow[0], g1.glow[1], g1.glow[2]);
        CHECK_STR_CONTAINS(line, glow);
        CHECK(nacre_material_gap_summary(m, 0, line, sizeof line) == 0 && line[0] == '\0');
        CHECK(nacre_material_gap_summary(m, 2, line, sizeof line) == 0);
        /* The stack albedo is the adding of the sheets and the slab, under the interface. */
        double want[3], got[3];
        CHECK(nacre_material_stack_albedo(m, got));
        nacre_gap_optics o;
        nacre_material_gap_optics(m, 1, &o);
        for (int c = 0; c < 3; ++c) {
            const nacre_layer *l0 = &m->layers[0], *l1 = &m->layers[1];
            double R = nacre_optics_add((nacre_slab){l1->base_color[c], 0, 0}, 0);
            R = nacre_optics_add(o.slab[c], R);
            const double t0 = (1 - (double)l0->opacity) * sqrt((double)l0->tint[c]);
            R = nacre_optics_add((nacre_slab){(double)l0->opacity * l0->base_color[c], t0, 0}, R);
            want[c] = nacre_optics_interface(R, m->ior, 1, 1);
            CHECK_NEAR(got[c], want[c], 1e-12);
        }
    }
    /* Written back as given; a material without them writes neither key (it saves as before). */
    const char *back = "test_optics_back.json";
    if (m) {
        CHECK_MSG(nacre_material_write(m, back, &err) == NACRE_OK, "%s", err.message);
        nacre_material *r = NULL;
        CHECK_MSG(nacre_material_load(back, &r, &err) == NACRE_OK, "%s", err.message);
        CHECK(r && r->layers[1].sigma_s[0] == m->layers[1].sigma_s[0] && r->layers[1].scatter_g == m->layers[1].scatter_g);
        nacre_material_destroy(r);
        nacre_material_destroy(m);
        m = nacre_material_create_default(2);
        if (m) m->layers[1].depth_m = 1e-3f;
        CHECK(m && nacre_material_write(m, back, &err) == NACRE_OK);
        FILE *b = fopen(back, "r");
        char text[8192] = "";
        if (b) text[fread(text, 1, sizeof text - 1, b)] = '\0', fclose(b);
        CHECK_MSG(!strstr(text, "sigma_s") && !strstr(text, "\"g\""), "%s", text);
        nacre_material_destroy(m);
        if (nt_failed == 0) remove(back);
    }
    f = fopen(path, "w");
    if (f) {
        fputs("{ \"nacre\": 1, \"layers\": [ {}, { \"depth\": 1, \"g\": 1.2 } ] }\n", f);
        fclose(f);
        m = NULL;
        CHECK(nacre_material_load(path, &m, &err) != NACRE_OK);
        CHECK_STR_CONTAINS(err.message, "\"g\" must be in [0, 0.99], got 1.2");
        nacre_material_destroy(m);
    }
    remove(path);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_optics");
    NT_RUN(test_km_ode);
    NT_RUN(test_km_limits);
    NT_RUN(test_stack_series);
    NT_RUN(test_diffuse_fresnel);
    NT_RUN(test_burley);
    NT_RUN(test_material_gap);
    NT_RUN(test_file_and_summary);
    return nt_finish("test_optics");
}
