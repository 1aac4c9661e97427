/* The GPU at its highest quality against the converged CPU reference (nacre/ref.h): every sample
 * material (every .json in materials/) in every lighting mode, on the heart, in two views.
 *
 * GPU: rgba32f light maps of 512 texels (the most that stays quick on lavapipe for 32 layers),
 * 64 taps (normal-taps: fewer for deep stacks, see tap_count). Reference: disc means to 1e-3
 * (the GPU's own errors are ~1e-2) and its light maps on the same 512 grid, so what is measured
 * is the GPU's sampling of the model (Poisson taps, mips, the footprint) rather than the
 * light-map resolution, which the reference converges separately.
 *
 * RMSE and max abs error are in linear light over the pixels both images cover, less a 1-pixel
 * band at silhouettes; no interior pixel may be covered by one image only. The tolerances were
 * set from measurements with margin (worst case of the five materials, in parentheses below)
 * and are tight enough that a wrong shader fails: a flipped parallax v offset, the tint left out
 * of the light reaching inner layers, the opacity scale ignored (each fails several cases).
 *
 * The references are committed data (tests/support/ref_store.h: tests/data/ref, keyed by a hash
 * of their inputs and of the reference's code; tools/refdata.sh regenerates and checks them), so
 * a run costs the GPU's renders; a reference whose inputs changed is computed (and said so).
 * ctest runs the suite split by material and mode (-p, tests/ref.cmake).
 *
 * Usage: test_ref_gpu [--write DIR] [material.json [mode]]   (default: all materials, all modes,
 * and heart with an ior, with and without Fresnel) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/ref.h"
#include "ref_store.h"
#include "render_util.h"
#include "testlib.h"

#define SIZE 64
#define MAX_MATERIALS 32
#define GPU_LIGHTMAP 512
#define REF_TOLERANCE 1e-3

typedef struct tolerance {
    double rmse, max_abs;
} tolerance;

/* Two views per case: the whole heart (silhouettes, minified textures, where the GPU's trilinear
 * mips stand against exact footprint means, most of all under the specular highlight), and a
 * narrow field of view on a patch of it, where texels are magnified so mip selection drops out
 * and what remains is the model's own sampling, pixel for pixel: Poisson taps against disc
 * integrals, light-map texels, parallax, opacity and tints. */
typedef struct view {
    const char *name;
    nacre_camera camera;
} view;

static const view VIEWS[2] = {
    {"whole", {.yaw_deg = 0, .pitch_deg = 15}},
    {"patch", {.yaw_deg = 30, .pitch_deg = 35, .fov_deg = 3}},
};

/* Per view and lighting mode (lightmap, normal-taps, blurred-normal): RMSE and max abs error,
 * linear. Measured worst cases: whole 0.0295/0.318, 0.0302/0.333, 0.0301/0.333 (alien: its
 * domed scales' specular on minified normals); patch 0.0055/0.051 (heart, 512-texel light
 * maps), 0.0116/0.033 (jelly at 16 taps), 0.0032/0.032 (heart). */
static const tolerance TOL[2][NACRE_LIGHTING_COUNT] = {
    {{0.045, 0.5}, {0.045, 0.5}, {0.045, 0.5}},
    {{0.010, 0.08}, {0.018, 0.06}, {0.007, 0.06}},
};

/* The patch view of a 32-layer stack costs the reference more than the rest of the test
 * together (a disc mean per layer per pixel at magnified texels); deep stacks get the whole
 * view only. */
#define PATCH_MAX_LAYERS 16

/* The most taps lavapipe compiles quickly. In normal-taps mode every tap of every layer is an
 * unrolled light evaluation, and compile time grows faster than that product (jelly's 8 layers:
 * 16 taps 12 s, 32 taps 36 s, 64 taps 85 s; 32 layers: 8 taps 33 s, 64 taps over 9 GiB). */
static int tap_count(const nacre_material *m)
{
    if (m->lighting != NACRE_LIGHTING_NORMAL_TAPS) return 64;
    return m->layer_count <= 2 ? 64 : m->layer_count <= 4 ? 32 : m->layer_count <= 8 ? 16 : 4;
}

static bool covered(const nacre_image *img, int x, int y)
{
    if (x < 0 || y < 0 || x >= img->width || y >= img->height) return false;
    return img->rgba[4 * ((size_t)y * img->width + x) + 3] > 0.5f;
}

typedef struct diff {
    double rmse, max_abs;
    int worst_x, worst_y;
    size_t compared, only_one; /* interior pixels covered in one image only */
} diff;

/* Over pixels covered in both whose 8 neighbours are covered in both. */
static diff compare(const nacre_image *gpu, const nacre_image *ref)
{
    diff d = {0};
    double sum = 0;
    for (int y = 0; y < gpu->height; ++y)
        for (int x = 0; x < gpu->width; ++x) {
            bool a = covered(gpu, x, y), b = covered(ref, x, y);
            bool interior = true;
            for (int dy = -1; dy <= 1 && interior; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (covered(gpu, x + dx, y + dy) != covered(ref, x + dx, y + dy) ||
                        !covered(gpu, x + dx, y + dy)) {
                        interior = false;
                        break;
                    }
            if (a != b) {
                /* Silhouettes may differ by a pixel; a hole inside the shape may not. */
                bool band = false;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                        if (!covered(gpu, x + dx, y + dy) || !covered(ref, x + dx, y + dy)) band = true;
                if (!band) d.only_one++;
                continue;
            }
            if (!a || !interior) continue;
            const float *p = gpu->rgba + 4 * ((size_t)y * gpu->width + x), *q = ref->rgba + 4 * ((size_t)y * ref->width + x);
            for (int c = 0; c < 3; ++c) {
                double e = fabs((double)p[c] - q[c]);
                sum += e * e;
                if (!(e <= d.max_abs)) d.max_abs = e, d.worst_x = x, d.worst_y = y;
            }
            d.compared++;
        }
    d.rmse = d.compared ? sqrt(sum / (3.0 * d.compared)) : INFINITY;
    return d;
}

static void write_pair(const char *dir, const char *name, const char *mode, const char *view, const nacre_image *gpu,
                       const nacre_image *ref)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s-%s-%s-gpu.exr", dir, name, mode, view);
    nacre_image_write(path, gpu, NULL);
    snprintf(path, sizeof path, "%s/%s-%s-%s-ref.exr", dir, name, mode, view);
    nacre_image_write(path, ref, NULL);
}

/* The refractive interface's settings a case adds to its material (ior 0: the file's own). */
typedef struct optics {
    float ior;
    bool fresnel;
    bool inner; /* heart's muscle made half clear over a third, constant layer: its normal map
                 * then refracts the view again for the layer below */
} optics;

/* The third layer of an `inner` case. */
static void add_backing(nacre_material *m)
{
    nacre_layer *l = &m->layers[m->layer_count - 1], *b = &m->layers[m->layer_count];
    memset(b, 0, sizeof *b);
    b->base_source = NACRE_SOURCE_CONSTANT, b->opacity_source = NACRE_SOURCE_CONSTANT, b->opacity = 1;
    b->base_color[0] = 0.7f, b->base_color[1] = 0.6f, b->base_color[2] = 0.2f;
    b->tint[0] = b->tint[1] = b->tint[2] = 1, b->blur[0] = b->blur[1] = b->blur[2] = 1;
    b->normal_strength = 1, b->depth_m = 0.002f;
    l->opacity = 0.5f;
    m->layer_count++;
}

/* The base maps' blur of the cases that follow (main sets it): "taps", or "pyramid" against
 * the reference's exact Gaussian. */
static nacre_base_blur g_base_blur = NACRE_BASE_BLUR_TAPS;

static void run_case(nacre_context *ctx, const char *path, nacre_lighting mode, bool interreflection,
                     const nacre_mesh *mesh, const char *write_dir, optics o, nacre_propagation prop)
{
    nacre_error err = {0};
    nacre_material *m = NULL;
    if (nacre_material_load(path, &m, &err) != NACRE_OK) {
        CHECK_MSG(0, "%s", err.message);
        return;
    }
    m->lighting = mode;
    m->interreflection = m->interreflection || interreflection;
    if (o.ior > 0) m->ior = o.ior, m->fresnel = o.fresnel;
    if (o.inner) add_backing(m);
    m->propagation = prop;
    if (g_base_blur != NACRE_BASE_BLUR_TAPS) m->base_blur = g_base_blur;
    m->taps = tap_count(m);
    m->lightmap_size = GPU_LIGHTMAP;
    double t0 = nt_now_s();
    nacre_renderer *r = NULL;
    nacre_renderer_desc rd = {.material = m, .mesh = mesh, .width = SIZE, .height = SIZE,
                              .lightmap_precision = NACRE_LIGHTMAP_FLOAT};
    nacre_result res = nacre_renderer_create(ctx, &rd, &r, &err);
    CHECK_MSG(res == NACRE_OK, "renderer for %s: %s", m->name, err.message);
    const int views = m->layer_count <= PATCH_MAX_LAYERS ? 2 : 1;
    for (int v = 0; v < views && res == NACRE_OK; ++v) {
        nacre_frame_desc f = {.camera = VIEWS[v].camera, .light_count = 1};
        f.lights[0] = rt_dir_light(35, 40, 1, 1, 1, 1);
        nacre_image gpu = {0}, ref = {0};
        res = nacre_renderer_render(r, &f, &err);
        if (res == NACRE_OK) res = nacre_renderer_read_image(r, &gpu, &err);
        CHECK_MSG(res == NACRE_OK, "GPU render of %s: %s", m->name, err.message);
        double t1 = nt_now_s();
        nacre_ref_stats st;
        nacre_ref_desc d = {.material = m, .mesh = mesh, .width = SIZE, .height = SIZE, .frame = f,
                            .tolerance = REF_TOLERANCE, .lightmap_size = m->lightmap_size, .stats = &st};
        rt_ref_origin origin;
        nacre_result rr = rt_ref_render(&d, &ref, &origin, &err);
        CHECK_MSG(rr == NACRE_OK, "reference of %s: %s", m->name, err.message);
        double t2 = nt_now_s();
        if (res == NACRE_OK && rr == NACRE_OK) {
            diff df = compare(&gpu, &ref);
            const tolerance *t = &TOL[v][mode];
            printf("%-7s %-14s %2d taps %s  rmse %.5f  max %.4f at (%2d,%2d)  over %4zu px  (gpu %.1f s, ref %s %.1f s, %llu discs, %llu unconverged)\n",
                   m->name, nacre_lighting_name(mode), m->taps, VIEWS[v].name, df.rmse, df.max_abs, df.worst_x, df.worst_y,
                   df.compared, t1 - t0, origin == RT_REF_STORED ? "stored" : "computed", t2 - t1,
                   (unsigned long long)st.disc_integrals, (unsigned long long)st.unconverged);
            fflush(stdout);
            CHECK_MSG(df.compared > (size_t)SIZE * SIZE / 4, "%s %s %s: only %zu pixels compared", m->name,
                      nacre_lighting_name(mode), VIEWS[v].name, df.compared);
            CHECK_MSG(df.only_one == 0, "%s %s %s: %zu interior pixels covered by one image only", m->name,
                      nacre_lighting_name(mode), VIEWS[v].name, df.only_one);
            CHECK_MSG(df.rmse <= t->rmse, "%s %s %s: rmse %.5f > %.5f", m->name, nacre_lighting_name(mode),
                      VIEWS[v].name, df.rmse, t->rmse);
            CHECK_MSG(df.max_abs <= t->max_abs, "%s %s %s: max abs %.4f > %.4f", m->name, nacre_lighting_name(mode),
                      VIEWS[v].name, df.max_abs, t->max_abs);
            if (write_dir) write_pair(write_dir, m->name, nacre_lighting_name(mode), VIEWS[v].name, &gpu, &ref);
        }
        nacre_image_free(&gpu);
        nacre_image_free(&ref);
        t0 = nt_now_s();
    }
    nacre_renderer_destroy(r);
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_ref_gpu");
    const char *write_dir = NULL;
    int a = 1;
    if (a + 1 < argc && !strcmp(argv[a], "--write")) write_dir = argv[a + 1], a += 2;
    char *mats[MAX_MATERIALS];
    int n = 0;
    int only_mode = -1;
    bool every = false; /* no material named: the optics cases too */
    if (a < argc) {
        mats[n++] = rt_strdup(argv[a++]);
        nacre_lighting l;
        if (a < argc && nacre_lighting_from_name(argv[a], &l)) only_mode = (int)l;
    } else {
        n = rt_list_materials(mats, MAX_MATERIALS);
        every = true;
    }
    CHECK_MSG(n > 0, "no materials found");
    nacre_context *ctx = rt_context_create();
    nacre_error err = {0};
    nacre_mesh *mesh = NULL;
    CHECK(nacre_mesh_create_builtin("heart", &mesh, &err) == NACRE_OK);
    for (int i = 0; i < n && mesh; ++i)
        for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode)
            if (only_mode < 0 || mode == only_mode) {
                char stem[256], name[320];
                snprintf(name, sizeof name, "%s/%s", rt_stem(stem, sizeof stem, mats[i]),
                         nacre_lighting_name((nacre_lighting)mode));
                NT_CASE(name, run_case(ctx, mats[i], (nacre_lighting)mode, false, mesh, write_dir,
                                       (optics){0, false, false}, NACRE_PROPAGATION_DISC));
            }
    /* Interreflection on (docs/technique.md 5.1) in every mode, on two sample materials it
     * changes (skin's red by 20%, jelly's by 3%): the same tolerances hold (measured, skin in
     * light-map mode, whole view: rmse 0.0022 on, 0.0020 off). */
    static const char *const BOUNCE[] = {"materials/skin.json", "materials/jelly.json"};
    for (size_t i = 0; i < sizeof BOUNCE / sizeof *BOUNCE && mesh && a >= argc; ++i)
        for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
            char stem[256], name[320];
            snprintf(name, sizeof name, "%s+interreflection/%s", rt_stem(stem, sizeof stem, BOUNCE[i]),
                     nacre_lighting_name((nacre_lighting)mode));
            NT_CASE(name, run_case(ctx, BOUNCE[i], (nacre_lighting)mode, true, mesh, write_dir,
                                   (optics){0, false, false}, NACRE_PROPAGATION_DISC));
        }
    /* The refracted transmission vector and Fresnel (material "ior", "fresnel") on heart, whose
     * outer normal map tilts the interface and whose specular takes F(V.H), in every mode, at
     * the same tolerances. */
    static const optics OPTICS[] = {{1.4f, false, false}, {1.4f, true, false}, {3.0f, true, false}, {1.4f, false, true}};
    /* And the optics test slab (tests/data/model): sharp checker edges 5 mm down, where the
     * refracted parallax is a third of the talk's at the patch view. */
    if (every && n < MAX_MATERIALS) mats[n++] = rt_strdup(nt_src("tests/data/model/optics_checker.json"));
    for (int i = 0; i < n && mesh && every; ++i) {
        char stem[256], name[320];
        rt_stem(stem, sizeof stem, mats[i]);
        if (strcmp(stem, "heart") && strcmp(stem, "optics_checker")) continue;
        for (size_t o = 0; o < sizeof OPTICS / sizeof *OPTICS; ++o)
            for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
                snprintf(name, sizeof name, "%s/%s/ior %g%s%s", stem, nacre_lighting_name((nacre_lighting)mode),
                         OPTICS[o].ior, OPTICS[o].fresnel ? " fresnel" : "", OPTICS[o].inner ? " inner" : "");
                NT_CASE(name, run_case(ctx, mats[i], (nacre_lighting)mode, false, mesh, write_dir, OPTICS[o],
                                       NACRE_PROPAGATION_DISC));
            }
    }
    /* The separable Gaussian propagation (material "propagation": "gaussian") against the
     * reference's exact Gaussian of the same sigma, at the light-map tolerances: every sample
     * material (skin's radii differ by channel), 64 taps (32 reads a side: the window unspread
     * up to sigma ~ 20 texels). */
    for (int i = 0; i < n && mesh && a >= argc; ++i) {
        char stem[256], name[320];
        snprintf(name, sizeof name, "%s/lightmap/gaussian", rt_stem(stem, sizeof stem, mats[i]));
        NT_CASE(name, run_case(ctx, mats[i], NACRE_LIGHTING_LIGHTMAP, false, mesh, write_dir, (optics){0, false, false},
                               NACRE_PROPAGATION_GAUSSIAN));
    }
    /* The pyramid propagation ("pyramid") against the same exact Gaussian, at the same
     * tolerances: its error is the pyramid's (binomial levels, the level mixture's shape). */
    for (int i = 0; i < n && mesh && a >= argc; ++i) {
        char stem[256], name[320];
        snprintf(name, sizeof name, "%s/lightmap/pyramid", rt_stem(stem, sizeof stem, mats[i]));
        NT_CASE(name, run_case(ctx, mats[i], NACRE_LIGHTING_LIGHTMAP, false, mesh, write_dir, (optics){0, false, false},
                               NACRE_PROPAGATION_PYRAMID));
    }
    /* base_blur "pyramid" (docs/technique.md 5.2) against the reference's exact Gaussian of the
     * disc's variance, at the same tolerances: every sample material in light-map mode, heart
     * in every mode (measured worst cases: whole 0.0186, alien; patch 0.0074, heart). */
    g_base_blur = NACRE_BASE_BLUR_PYRAMID;
    for (int i = 0; i < n && mesh && a >= argc; ++i) {
        char stem[256], name[320];
        rt_stem(stem, sizeof stem, mats[i]);
        for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
            if (mode != NACRE_LIGHTING_LIGHTMAP && strcmp(stem, "heart")) continue;
            snprintf(name, sizeof name, "%s/%s/base-pyramid", stem, nacre_lighting_name((nacre_lighting)mode));
            NT_CASE(name, run_case(ctx, mats[i], (nacre_lighting)mode, false, mesh, write_dir,
                                   (optics){0, false, false}, NACRE_PROPAGATION_DISC));
        }
    }
    g_base_blur = NACRE_BASE_BLUR_TAPS;
    nacre_mesh_destroy(mesh);
    for (int i = 0; i < n; ++i) free(mats[i]);
    rt_context_finish(ctx);
    return nt_finish("test_ref_gpu");
}
