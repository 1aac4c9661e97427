/* Stability over the view: views from 0 to 89.99 degrees off the normal (and beyond, normals
 * turned away from the viewer), and normal maps whose normals point below the horizon, have
 * (nearly) zero length or hold non-finite texels. For every case, in all three lighting modes:
 * no NaN or Inf in the image or in any light map (read back); the image changes continuously
 * with the angle (neighbouring angles differ by less than a stated bound); a white, fully lit,
 * specular-free material never returns more than the light that falls on it.
 *
 * The angle sweep tilts the plane's shading normal instead of moving the camera: the geometry,
 * and so the pixel grid, stay put while every pixel sees the view at the tilt angle from its
 * normal, which makes neighbouring angles comparable pixel by pixel up to 89.99 degrees (where
 * a real plane covers no pixels at all). A real camera sweep to 89.99 degrees, close up, checks
 * finiteness and the energy bound on the true geometry. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_util.h"
#include "test_stability_util.h"
#include "testlib.h"

/* Bounds on neighbouring angles of the sweeps below: max |difference| of any channel of any
 * pixel. Measured on lavapipe (docs/stability.md: 0.249, 0.053, 0.145) plus about 40 %; the
 * bisection check below is what tells a steep but continuous change from a jump. */
#define BOUND_ANGLE_TEXTURED 0.35
#define BOUND_ANGLE_WHITE 0.08
/* Normal-map tilt, 10 degree steps of the stored normal (8-bit texels). */
#define BOUND_NORMAL_TILT 0.2
/* With Fresnel (test_optics): 1 - F(N.V) falls from 0.97 to 0 over the last 20 degrees at ior
 * 1.4, steeper than mu^e; measured 0.4985 (textured, 50..60 with the bump map's slopes), 0.1357
 * (white, 75..80), 0.256 (normal tilt 60..80 at ior 1), plus about 40 %. */
#define BOUND_OPTICS_TEXTURED 0.7
#define BOUND_OPTICS_WHITE 0.19
#define BOUND_OPTICS_TILT 0.36
/* Energy: the half-float light maps and colour target round to 2^-11 relative. */
#define ENERGY_TOL 2e-3

static const double TAU = 6.283185307179586;
/* Far and narrow (4 degrees): every pixel sees the plane within 2 degrees of the nominal tilt. */
#define TILT_CAMERA {.distance = 2.8f, .fov_deg = 4.0f}
static const float AMBIENT = 0.03f, INTENSITY = 1.0f;

/* A constant stored normal; user points at the three encoded values. */
static void const_texel(double u, double v, const void *user, float p[4])
{
    (void)u, (void)v;
    const float *c = user;
    p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 1;
}

typedef struct tex {
    char base[2048], bump[2048];
} tex;

/* Textured, three layers: a base map with alpha and a normal map outside, a textured half-clear
 * middle layer 1 mm down, an opaque backing 2 mm further; specular on. */
static nacre_material *textured(const tex *t)
{
    nacre_material *m = nacre_material_create_default(3);
    m->lightmap_size = 64;
    m->specular_strength = 0.5f;
    nacre_layer *l = m->layers;
    l[0].base_source = NACRE_SOURCE_MAP, l[0].base_path = rt_strdup(t->base);
    l[0].opacity_source = NACRE_SOURCE_BASE_ALPHA, l[0].opacity = 0.6f;
    l[0].normal_path = rt_strdup(t->bump);
    l[1].base_source = NACRE_SOURCE_MAP, l[1].base_path = rt_strdup(t->base);
    l[1].opacity = 0.5f, l[1].depth_m = 0.001f;
    l[1].tint[0] = 1, l[1].tint[1] = 0.6f, l[1].tint[2] = 0.4f;
    l[2].depth_m = 0.002f;
    l[2].base_color[0] = 0.6f, l[2].base_color[1] = 0.1f, l[2].base_color[2] = 0.1f;
    return m;
}

/* White and specular-free: the energy-bound material. A partly clear surface over a clear
 * layer over an opaque backing, all white, tints 1. */
static nacre_material *white(void)
{
    nacre_material *m = nacre_material_create_default(3);
    m->lightmap_size = 64;
    for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) m->layers[k].base_color[c] = 1.0f;
    m->layers[0].opacity = 0.3f;
    m->layers[1].opacity = 0.0f, m->layers[1].depth_m = 0.001f;
    m->layers[2].depth_m = 0.002f;
    for (int c = 0; c < 3; ++c) m->ambient[c] = AMBIENT;
    return m;
}

static const float LIMIT[3] = {0.03f + 1.0f, 0.03f + 1.0f, 0.03f + 1.0f};

static void check_energy(const st_frame *f, const char *label)
{
    double ex = st_energy_excess(&f->img, LIMIT);
    CHECK_MSG(ex <= ENERGY_TOL * LIMIT[0], "%s: a pixel exceeds ambient + light by %.4g", label, ex);
}

/* Continuity: the sweep's largest neighbour difference must stay under the stated bound, and
 * bisecting that worst step six times (to 1/64 of it) must shrink the difference at least to
 * REFINE_SHRINK of it (plus REFINE_FLOOR for 8-bit texels and half floats): a jump would not
 * shrink at all. pow(mu, e) with e = 1/3 shrinks by 64^(1/3) = 4 at the worst. */
#define REFINE_LEVELS 6
#define REFINE_SHRINK 0.35
#define REFINE_FLOOR 0.01

typedef struct tilt_job {
    nacre_context *ctx;
    const nacre_material *m;
    nacre_shading_path path;
} tilt_job;

static bool render_tilt(double angle, void *user, st_frame *out)
{
    const tilt_job *j = user;
    nacre_mesh *mesh = st_tilted_plane(angle);
    CHECK(mesh != NULL);
    if (!mesh) return false;
    float nd[3];
    st_tilted_normal(angle, nd);
    nacre_frame_desc fr = {.camera = TILT_CAMERA, .light_count = 1};
    fr.lights[0] = st_light_along(nd, INTENSITY);
    char label[160];
    snprintf(label, sizeof label, "%s %s tilt %g", j->m->name, nacre_lighting_name(j->m->lighting), angle);
    bool ok = st_render(j->ctx, j->m, mesh, &(st_opts){.frame = &fr, .path = j->path}, label, out);
    nacre_mesh_destroy(mesh);
    if (ok) CHECK_MSG(out->covered == 64 * 64, "%s: covers %zu pixels", label, out->covered);
    return ok;
}

typedef struct sweep_stats {
    double max_step;  /* largest neighbour difference */
    double lo, hi;    /* the step where it happened */
    double max_excess;
} sweep_stats;

/* A parameter sweep: every value rendered, neighbours compared (up to `continuous_to`), the
 * energy bound checked when asked. */
static sweep_stats sweep(st_render_fn fn, void *user, const double *values, int n, double continuous_to, bool energy,
                         const char *label)
{
    sweep_stats s = {0, 0, 0, -INFINITY};
    st_frame prev = {0};
    bool have_prev = false;
    for (int i = 0; i < n; ++i) {
        st_frame f;
        if (!fn(values[i], user, &f)) continue;
        if (energy) {
            char l2[160];
            snprintf(l2, sizeof l2, "%s at %g", label, values[i]);
            check_energy(&f, l2);
            double ex = st_energy_excess(&f.img, LIMIT);
            if (ex > s.max_excess) s.max_excess = ex;
        }
        if (have_prev && values[i] <= continuous_to) {
            st_diff d = st_image_diff(&prev.img, &f.img);
            if (d.max_abs > s.max_step) s.max_step = d.max_abs, s.lo = values[i - 1], s.hi = values[i];
        }
        if (have_prev) st_frame_free(&prev);
        prev = f;
        have_prev = true;
    }
    if (have_prev) st_frame_free(&prev);
    return s;
}

/* Bisects the sweep's worst step and checks the difference shrinks. */
static void refine(st_render_fn fn, void *user, const sweep_stats *s, const char *label)
{
    double d[REFINE_LEVELS + 1];
    if (!st_bisect(fn, user, s->lo, s->hi, REFINE_LEVELS, d)) return;
    printf("    refined %g..%g:", s->lo, s->hi);
    for (int l = 0; l <= REFINE_LEVELS; ++l) printf(" %.4f", d[l]);
    printf("\n");
    CHECK_MSG(d[REFINE_LEVELS] <= REFINE_SHRINK * d[0] + REFINE_FLOOR,
              "%s: the step %g..%g does not shrink under bisection (%.4f -> %.4f): a jump", label, s->lo, s->hi,
              d[0], d[REFINE_LEVELS]);
}

/* Finer towards grazing, where mu^e_k (e_k < 1) is steepest. */
static const double VIEW_ANGLES[] = {0,  10, 20, 30, 40, 50, 60, 70, 75,    80,    82,    84,  86,  87,  88,
                                     89, 89.5, 89.75, 89.9, 89.99, 90.01, 91, 100, 135, 180};

static void test_tilt(nacre_context *ctx, const tex *t)
{
    const double *angles = VIEW_ANGLES;
    const int n = (int)(sizeof VIEW_ANGLES / sizeof *VIEW_ANGLES);
    nacre_material *mats[2] = {textured(t), white()};
    const char *names[2] = {"textured", "white"};
    const double bounds[2] = {BOUND_ANGLE_TEXTURED, BOUND_ANGLE_WHITE};
    printf("view tilt sweep 0..89.99 deg (and to 180: normal turned away), %d angles\n", n);
    for (int mi = 0; mi < 2; ++mi) {
        free(mats[mi]->name);
        mats[mi]->name = rt_strdup(names[mi]);
        for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
            mats[mi]->lighting = (nacre_lighting)mode;
            tilt_job job = {ctx, mats[mi], NACRE_PATH_AUTO};
            char label[64];
            snprintf(label, sizeof label, "%s %s", names[mi], nacre_lighting_name((nacre_lighting)mode));
            sweep_stats s = sweep(render_tilt, &job, angles, n, 90.0, mi == 1, label);
            printf("  %-24s largest neighbour difference %.4f (%g..%g deg)", label, s.max_step, s.lo, s.hi);
            if (mi == 1) printf(", energy excess %.2e", s.max_excess);
            printf("\n");
            CHECK_MSG(s.max_step < bounds[mi], "%s: neighbouring angles differ by %.4f (bound %.3f)", label, s.max_step,
                      bounds[mi]);
            refine(render_tilt, &job, &s, label);
        }
    }
    /* The compute path shades with the same function; a few angles there too. */
    static const double few[] = {0, 60, 89, 89.99, 135};
    for (int mi = 0; mi < 2; ++mi) {
        mats[mi]->lighting = NACRE_LIGHTING_LIGHTMAP;
        tilt_job job = {ctx, mats[mi], NACRE_PATH_COMPUTE};
        sweep(render_tilt, &job, few, 5, 0, mi == 1, "compute path");
    }
    for (int mi = 0; mi < 2; ++mi) nacre_material_destroy(mats[mi]);
}

/* The real plane and sphere under a real camera, up to 89.99 degrees; close up (5 cm) from 85
 * degrees, where the fitted view shrinks the plane below a pixel. Light along +Z (the plane's
 * normal): fully lit. */
static void test_camera(nacre_context *ctx, const tex *t)
{
    nacre_mesh *plane = NULL, *sphere = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &plane, NULL) == NACRE_OK);
    CHECK(nacre_mesh_create_builtin("sphere", &sphere, NULL) == NACRE_OK);
    if (!plane || !sphere) return;
    static const float pitches[] = {0, 30, 60, 80, 85, 89, 89.9f, 89.99f};
    nacre_material *mats[2] = {textured(t), white()};
    const char *names[2] = {"textured", "white"};
    size_t worst_cover = (size_t)-1;
    for (int mi = 0; mi < 2; ++mi)
        for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
            mats[mi]->lighting = (nacre_lighting)mode;
            for (int pi = 0; pi < 8; ++pi)
                for (int close = 0; close < 2; ++close) {
                    if (close && pitches[pi] < 85) continue;
                    nacre_frame_desc fr = {.camera = {.pitch_deg = pitches[pi], .distance = close ? 0.05f : 0},
                                           .light_count = 1};
                    fr.lights[0] = st_light_along((const float[3]){0, 0, 1}, INTENSITY);
                    char label[160];
                    snprintf(label, sizeof label, "%s %s plane pitch %g%s", names[mi],
                             nacre_lighting_name((nacre_lighting)mode), pitches[pi], close ? " close" : "");
                    st_frame f;
                    if (!st_render(ctx, mats[mi], plane, &(st_opts){.frame = &fr}, label, &f)) continue;
                    if (close && f.covered < worst_cover) worst_cover = f.covered;
                    if (mi == 1) check_energy(&f, label);
                    st_frame_free(&f);
                }
            /* The sphere's rim is grazing everywhere; the light comes from the camera. */
            nacre_frame_desc fr = {.camera = {.pitch_deg = 20}, .light_count = 1};
            float d[3];
            nacre_light_direction(0, 20, d);
            fr.lights[0] = st_light_along(d, INTENSITY);
            char label[128];
            snprintf(label, sizeof label, "%s %s sphere", names[mi], nacre_lighting_name((nacre_lighting)mode));
            st_frame f;
            if (st_render(ctx, mats[mi], sphere, &(st_opts){.frame = &fr}, label, &f)) {
                if (mi == 1) check_energy(&f, label);
                st_frame_free(&f);
            }
        }
    printf("real camera 0..89.99 deg: finite, energy bounded; close-up views cover >= %zu pixels\n", worst_cover);
    CHECK(worst_cover > 100);
    for (int mi = 0; mi < 2; ++mi) nacre_material_destroy(mats[mi]);
    nacre_mesh_destroy(plane);
    nacre_mesh_destroy(sphere);
}

typedef struct normal_job {
    nacre_context *ctx;
    nacre_material *m; /* layer 0's normal map is rewritten for each angle */
    const nacre_mesh *mesh;
    const nacre_frame_desc *frame;
} normal_job;

/* One stored normal tilted by `deg` from +z towards +y: beyond 90 it points below the horizon. */
static bool render_normal_tilt(double deg, void *user, st_frame *out)
{
    const normal_job *j = user;
    double a = deg * TAU / 360;
    float enc[3] = {0.5f, (float)(0.5 + 0.5 * sin(a)), (float)(0.5 + 0.5 * cos(a))};
    CHECK(rt_write_texture(j->m->layers[0].normal_path, 4, 4, true, const_texel, enc));
    char label[128];
    snprintf(label, sizeof label, "normal map %g deg %s", deg, nacre_lighting_name(j->m->lighting));
    return st_render(j->ctx, j->m, j->mesh, &(st_opts){.frame = j->frame}, label, out);
}

/* Outer normal maps holding one stored normal, tilted from +z over the horizon to -z (below
 * it), 8-bit like every map; then near-zero normals, and maps with NaN and Inf texels. */
static void test_normal_maps(nacre_context *ctx)
{
    nacre_mesh *plane = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &plane, NULL) == NACRE_OK);
    if (!plane) return;
    char path[2048];
    nacre_material *m = white();
    m->layers[0].normal_path = rt_strdup(rt_scratch(path, sizeof path, "stab_normal.png"));
    nacre_frame_desc fr = {.camera = {.pitch_deg = 30}, .light_count = 1};
    fr.lights[0] = st_light_along((const float[3]){0, 0, 1}, INTENSITY);
    static const double tilts[] = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140, 150, 160, 170, 180};
    for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
        m->lighting = (nacre_lighting)mode;
        normal_job job = {ctx, m, plane, &fr};
        char label[64];
        snprintf(label, sizeof label, "normal map %s", nacre_lighting_name(m->lighting));
        sweep_stats s = sweep(render_normal_tilt, &job, tilts, 19, 180, true, label);
        printf("normal map tilted 0..180 deg (%s): largest 10-degree step %.4f (%g..%g deg)\n",
               nacre_lighting_name(m->lighting), s.max_step, s.lo, s.hi);
        CHECK_MSG(s.max_step < BOUND_NORMAL_TILT, "%s: neighbours differ by %.4f", label, s.max_step);
        refine(render_normal_tilt, &job, &s, label);
    }

    /* Near-zero normals: an 8-bit map cannot store 0 (2t - 1 is never 0 for t = k/255), so
     * the shortest is (1,1,1)/255 from texels 128; with strength 0 only z = +-1/255 remains,
     * which normalizes to straight up or straight down. All must stay finite. */
    static const float zero_like[][3] = {{128 / 255.f, 128 / 255.f, 128 / 255.f},
                                         {127 / 255.f, 127 / 255.f, 127 / 255.f},
                                         {128 / 255.f, 128 / 255.f, 127 / 255.f},
                                         {0, 0, 0},
                                         {0.5f, 0.5f, 0.5f}};
    for (int s = 0; s < 2; ++s)
        for (size_t i = 0; i < sizeof zero_like / sizeof *zero_like; ++i)
            for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
                m->lighting = (nacre_lighting)mode;
                m->layers[0].normal_strength = s ? 0.0f : 1.0f;
                CHECK(rt_write_texture(m->layers[0].normal_path, 2, 2, true, const_texel, zero_like[i]));
                char label[128];
                snprintf(label, sizeof label, "near-zero normal %zu strength %d %s", i, !s, nacre_lighting_name(m->lighting));
                st_frame f;
                if (st_render(ctx, m, plane, &(st_opts){.frame = &fr}, label, &f)) {
                    check_energy(&f, label);
                    st_frame_free(&f);
                }
            }
    m->layers[0].normal_strength = 1.0f;
    nacre_material_destroy(m);

    /* Non-finite texels: EXR maps (float) holding NaN, +Inf and -Inf, as the normal map of
     * both layers, the base map and the opacity map. */
    const char *exr = rt_scratch(path, sizeof path, "stab_nonfinite.exr");
    enum { N = 8 };
    nacre_image img = {N, N, malloc(sizeof(float) * 4 * N * N)};
    const float specials[4] = {NAN, INFINITY, -INFINITY, 0.5f};
    for (int i = 0; i < N * N * 4; ++i) img.rgba[i] = specials[(i / 4 + i) % 4];
    nacre_error err = {0};
    CHECK(nacre_image_write(exr, &img, &err) == NACRE_OK);
    free(img.rgba);
    nacre_image back;
    if (nacre_image_read(exr, &back, &err) == NACRE_OK) {
        size_t bad = rt_count_nonfinite(&back);
        CHECK_MSG(bad > 0, "the EXR should hold non-finite texels, holds %zu", bad);
        nacre_image_free(&back);
    }
    m = textured(&(tex){{0}, {0}});
    for (int k = 0; k < 2; ++k) {
        free(m->layers[k].base_path), free(m->layers[k].normal_path);
        m->layers[k].base_path = rt_strdup(exr), m->layers[k].normal_path = rt_strdup(exr);
    }
    m->layers[1].opacity_source = NACRE_SOURCE_MAP, m->layers[1].opacity_path = rt_strdup(exr);
    for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode)
        for (int pitch = 0; pitch <= 80; pitch += 40) {
            m->lighting = (nacre_lighting)mode;
            nacre_frame_desc f2 = {.camera = {.pitch_deg = (float)pitch}};
            char label[128];
            snprintf(label, sizeof label, "non-finite texels %s pitch %d", nacre_lighting_name(m->lighting), pitch);
            st_frame f;
            if (st_render(ctx, m, plane, &(st_opts){.frame = &f2}, label, &f)) st_frame_free(&f);
        }
    printf("near-zero normals and NaN/Inf texels: finite\n");
    nacre_material_destroy(m);
    nacre_mesh_destroy(plane);
}

/* The refractive interface (material "ior", "fresnel"): ior 1, 1.4 and 3, with and without
 * Fresnel, over the view sweep to 89.99 degrees and beyond, with an inner normal map bending the
 * refracted vector again (layer 1 takes the bump map too); and the outer normal map tilted over
 * the horizon at ior 1 and 3 with Fresnel. Finite, continuous, energy bounded, as above. */
static void test_optics(nacre_context *ctx, const tex *t)
{
    const double *angles = VIEW_ANGLES;
    const int n = (int)(sizeof VIEW_ANGLES / sizeof *VIEW_ANGLES);
    static const struct { float ior; bool fresnel; } cases[] = {{1, false}, {1, true}, {1.4f, true}, {3, false}, {3, true}};
    nacre_material *mats[2] = {textured(t), white()};
    const char *names[2] = {"textured", "white"};
    const double bounds[2] = {BOUND_OPTICS_TEXTURED, BOUND_OPTICS_WHITE};
    mats[0]->layers[1].normal_path = rt_strdup(t->bump);
    for (int mi = 0; mi < 2; ++mi)
        for (size_t c = 0; c < sizeof cases / sizeof *cases; ++c) {
            mats[mi]->ior = cases[c].ior, mats[mi]->fresnel = cases[c].fresnel;
            /* Normal taps on the hardest case only: it is the lighting mode with most work per pixel. */
            int modes = cases[c].ior == 3 && cases[c].fresnel ? 2 : 1;
            for (int mode = 0; mode < modes; ++mode) {
                mats[mi]->lighting = (nacre_lighting)mode;
                tilt_job job = {ctx, mats[mi], NACRE_PATH_AUTO};
                char label[96];
                snprintf(label, sizeof label, "%s ior %g%s %s", names[mi], cases[c].ior, cases[c].fresnel ? " fresnel" : "",
                         nacre_lighting_name((nacre_lighting)mode));
                sweep_stats s = sweep(render_tilt, &job, angles, n, 90.0, mi == 1, label);
                printf("  %-40s largest neighbour difference %.4f (%g..%g deg)\n", label, s.max_step, s.lo, s.hi);
                CHECK_MSG(s.max_step < bounds[mi], "%s: neighbouring angles differ by %.4f (bound %.3f)", label,
                          s.max_step, bounds[mi]);
                if (modes == 2 || cases[c].ior == 1.4f) refine(render_tilt, &job, &s, label);
            }
        }
    /* Flat normals and ior 1: refraction is the talk's vector (T = -V), so the image is the
     * talk's up to rounding, at every view. */
    nacre_material *flat = mats[0];
    flat->lighting = NACRE_LIGHTING_LIGHTMAP, flat->fresnel = false;
    for (int k = 0; k < 2; ++k) free(flat->layers[k].normal_path), flat->layers[k].normal_path = NULL;
    static const double flat_views[] = {0, 45, 80, 89};
    for (int i = 0; i < 4; ++i) {
        tilt_job job = {ctx, flat, NACRE_PATH_AUTO};
        st_frame a, b;
        flat->ior = 0;
        bool ok = render_tilt(flat_views[i], &job, &a);
        flat->ior = 1;
        if (ok && render_tilt(flat_views[i], &job, &b)) {
            st_diff d = st_image_diff(&a.img, &b.img);
            printf("  flat, ior 1 against the talk's at %g deg: max %.2e\n", flat_views[i], d.max_abs);
            CHECK_MSG(d.max_abs <= 2e-3, "ior 1 on flat normals at %g deg differs from the talk's by %.4g", flat_views[i],
                      d.max_abs);
            st_frame_free(&b);
        }
        if (ok) st_frame_free(&a);
    }
    for (int mi = 0; mi < 2; ++mi) nacre_material_destroy(mats[mi]);

    nacre_mesh *plane = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &plane, NULL) == NACRE_OK);
    if (!plane) return;
    char path[2048];
    nacre_material *m = white();
    m->layers[0].normal_path = rt_strdup(rt_scratch(path, sizeof path, "stab_optics_normal.png"));
    m->fresnel = true;
    nacre_frame_desc fr = {.camera = {.pitch_deg = 30}, .light_count = 1};
    fr.lights[0] = st_light_along((const float[3]){0, 0, 1}, INTENSITY);
    static const double tilts[] = {0, 20, 40, 60, 80, 90, 100, 120, 140, 160, 180};
    for (int i = 0; i < 2; ++i) {
        m->ior = i ? 3.0f : 1.0f;
        normal_job job = {ctx, m, plane, &fr};
        char label[64];
        snprintf(label, sizeof label, "normal map ior %g fresnel", m->ior);
        sweep_stats s = sweep(render_normal_tilt, &job, tilts, 11, 180, true, label);
        printf("  %-40s largest 20-degree step %.4f (%g..%g deg)\n", label, s.max_step, s.lo, s.hi);
        CHECK_MSG(s.max_step < BOUND_OPTICS_TILT, "%s: neighbours differ by %.4f", label, s.max_step);
        refine(render_normal_tilt, &job, &s, label);
    }
    nacre_material_destroy(m);
    nacre_mesh_destroy(plane);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_stability_view");
    nacre_context *ctx = rt_context_create();
    tex t;
    rt_scratch(t.base, sizeof t.base, "stab_view_base.png");
    rt_scratch(t.bump, sizeof t.bump, "stab_view_bump.png");
    CHECK(rt_write_texture(t.base, 64, 64, false, st_base_texel, NULL));
    CHECK(rt_write_texture(t.bump, 64, 64, true, st_bump_texel, NULL));
    NT_RUN_WITH(test_tilt, ctx, &t);
    NT_RUN_WITH(test_camera, ctx, &t);
    NT_RUN_WITH(test_normal_maps, ctx);
    NT_RUN_WITH(test_optics, ctx, &t);
    rt_context_finish(ctx);
    return nt_finish("test_stability_view");
}
