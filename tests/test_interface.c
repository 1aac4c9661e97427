/* The interface's closure (material "ior" with "fresnel"; shaders/interface.glsl,
 * docs/technique.md section 5), on lavapipe and on the CPU reference: uniform constant stacks on
 * the plane, seen and lit face on, flat normals, ambient 0, the view falloff out of the way.
 * Every pixel equals the optics module's closed form, nacre_optics_interface(R, n, 1, 1) =
 * (1 - F_0)^2 R / (n^2 (1 - r_i R)), with R the stack's reflectance: from the adding equations
 * (nacre_material_stack_albedo) with interreflection on, the single-scattering sum with it off.
 * Without "fresnel" (ior alone) nothing closes the stack: R itself. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "nacre/optics.h"
#include "nacre/ref.h"
#include "render_util.h"
#include "testlib.h"

#define SIZE 24
/* rgba16f output and half-float light maps; the corners see the interface 17 degrees off the
 * normal, where 1 - F is 4e-4 lower than face on. */
#define REL_TOL 4e-3
#define ABS_TOL 1.5e-3

typedef struct stack {
    const char *name;
    int n;
    float alpha[3], base[3][3], tint[3][3]; /* linear */
} stack;

static const stack STACKS[] = {
    {"white-half-over-white", 2, {0.5f, 1}, {{1, 1, 1}, {1, 1, 1}}, {{1, 1, 1}, {1, 1, 1}}},
    {"coloured-tinted", 3, {0.3f, 0.6f, 1}, {{0.9f, 0.5f, 0.2f}, {0.3f, 0.8f, 0.6f}, {0.7f, 0.2f, 0.1f}},
     {{0.8f, 0.9f, 0.5f}, {0.9f, 0.7f, 0.6f}, {1, 1, 1}}},
    {"dark-opaque", 1, {1}, {{0.05f, 0.2f, 0.5f}}, {{1, 1, 1}}},
};

static nacre_material *material_of(const stack *s, float ior, bool fresnel, bool interreflection)
{
    nacre_material *m = nacre_material_create_default(s->n);
    m->ambient[0] = m->ambient[1] = m->ambient[2] = 0;
    m->specular_strength = 0;
    m->lightmap_size = 64;
    m->view_falloff_m = 1e3f; /* mu^e_k = 1: the closed form has no view falloff */
    m->interreflection = interreflection;
    m->ior = ior, m->fresnel = fresnel;
    for (int k = 0; k < s->n; ++k) {
        nacre_layer *l = &m->layers[k];
        l->opacity = s->alpha[k];
        memcpy(l->base_color, s->base[k], sizeof l->base_color);
        memcpy(l->tint, s->tint[k], sizeof l->tint);
        l->depth_m = k ? 5e-4f : 0;
    }
    return m;
}

/* One scattering per layer: sum_k T_k alpha_k B_k E_k, T and E products of (1 - alpha) (E tinted). */
static double single(const stack *s, int c)
{
    double sum = 0, T = 1, E = 1;
    for (int k = 0; k < s->n; ++k) {
        sum += T * s->alpha[k] * s->base[k][c] * E;
        T *= 1 - s->alpha[k];
        E *= (1 - s->alpha[k]) * s->tint[k][c];
    }
    return sum;
}

static void expect(const char *what, const nacre_image *img, const double want[3])
{
    size_t covered = 0, bad = 0;
    double worst = 0;
    for (size_t i = 0; i < (size_t)img->width * img->height; ++i) {
        const float *p = img->rgba + 4 * i;
        if (!(p[3] > 0.5f)) continue;
        covered++;
        for (int c = 0; c < 3; ++c) {
            double d = fabs(p[c] - want[c]);
            if (!(d <= REL_TOL * want[c] + ABS_TOL)) bad++;
            if (d > worst || !isfinite(p[c])) worst = isfinite(p[c]) ? d : INFINITY;
        }
    }
    printf("  %-44s want (%.5f %.5f %.5f)  max err %.2e over %zu px\n", what, want[0], want[1], want[2], worst, covered);
    CHECK_MSG(covered > SIZE * SIZE / 2, "%s: only %zu px covered", what, covered);
    CHECK_MSG(bad == 0, "%s: %zu channels off the closed form by more than rel %g + %g (worst %.3g)", what, bad, REL_TOL,
              ABS_TOL, worst);
}

static void test_closure(nacre_context *ctx, const nacre_mesh *plane, const stack *s)
{
    nacre_frame_desc f = {.camera = {.yaw_deg = 0, .pitch_deg = 0}, .light_count = 1};
    f.lights[0] = rt_dir_light(0, 0, 1, 1, 1, 1);
    const float n = 1.4f;
    for (int variant = 0; variant < 3; ++variant) {
        /* 0: fresnel, interreflection on; 1: fresnel, off; 2: ior alone, on (no closure). */
        bool fresnel = variant < 2, on = variant != 1;
        nacre_material *m = material_of(s, n, fresnel, on);
        double R[3], want[3];
        m->ior = 0; /* the stack's own reflectance, unclosed */
        CHECK(nacre_material_stack_albedo(m, R));
        m->ior = n;
        for (int c = 0; c < 3; ++c) {
            double r = on ? R[c] : single(s, c);
            want[c] = fresnel ? nacre_optics_interface(r, n, 1, 1) : r;
        }
        if (on && fresnel) {
            double closed[3]; /* the module's own closure of the same stack */
            CHECK(nacre_material_stack_albedo(m, closed));
            for (int c = 0; c < 3; ++c) CHECK_NEAR(closed[c], want[c], 1e-9);
        }
        for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
            m->lighting = (nacre_lighting)mode;
            char what[160];
            nacre_image gpu, ref;
            if (!rt_render(ctx, m, plane, SIZE, SIZE, NACRE_PATH_AUTO, &f, &gpu, NULL)) {
                CHECK_MSG(0, "%s: GPU render failed", s->name);
                continue;
            }
            snprintf(what, sizeof what, "%s %s%s %s gpu", s->name, fresnel ? "fresnel" : "ior", on ? "+ir" : "",
                     nacre_lighting_name(m->lighting));
            expect(what, &gpu, want);
            nacre_image_free(&gpu);
            nacre_error err = {0};
            nacre_ref_desc d = {.material = m, .mesh = plane, .width = SIZE, .height = SIZE, .frame = f,
                                .tolerance = 1e-3, .lightmap_size = m->lightmap_size};
            if (nacre_ref_render(&d, &ref, &err) != NACRE_OK) {
                CHECK_MSG(0, "reference: %s", err.message);
                continue;
            }
            snprintf(what, sizeof what, "%s %s%s %s ref", s->name, fresnel ? "fresnel" : "ior", on ? "+ir" : "",
                     nacre_lighting_name(m->lighting));
            expect(what, &ref, want);
            nacre_image_free(&ref);
        }
        nacre_material_destroy(m);
    }
}

/* The specialization constant is the optics module's r_i (what the shaders divide by). */
static void test_constant(void)
{
    nacre_material *m = nacre_material_create_default(1);
    m->ior = 1.4f, m->fresnel = true;
    CHECK_NEAR(nacre_optics_internal_reflectance(1.4), 1 - (1 - nacre_optics_diffuse_fresnel(1.4)) / 1.96, 1e-12);
    CHECK_NEAR(nacre_optics_internal_reflectance(1.0), 0.0, 0.0);
    /* 0.53 of a diffuse layer's light at n = 1.4 (docs/technique.md, section 5). */
    CHECK_NEAR(nacre_optics_internal_reflectance(1.4), 0.53, 0.01);
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_interface");
    (void)argc;
    NT_RUN(test_constant);
    nacre_context *ctx = rt_context_create();
    nacre_error err = {0};
    nacre_mesh *plane = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    for (size_t i = 0; i < sizeof STACKS / sizeof *STACKS && plane; ++i) {
        char name[96];
        snprintf(name, sizeof name, "test_closure/%s", STACKS[i].name);
        NT_CASE(name, test_closure(ctx, plane, &STACKS[i]));
    }
    nacre_mesh_destroy(plane);
    rt_context_finish(ctx);
    return nt_finish("test_interface");
}
