/* nacre_ref_render: the converged CPU reference (nacre/ref.h). The stages:
 *   1. the scene: per-layer parameters and lights from engine/params/params.c, as the renderer
 *      gets them, the material maps as texture.c loads them, a BVH over the mesh;
 *   2. light-map mode: the outer light map at the reference resolution, then the texels the
 *      inner layers need;
 *   3. every pixel's ray and surface, then layer after layer: propagate light map k (light-map
 *      mode), composite layer k into every pixel; then the specular term.
 * Items (pixel rows, light-map rows) run on `threads` workers and write disjoint outputs, so the
 * image is the same for any thread count.
 *
 * Cost and accuracy (measured figures: docs/performance.md, "Figures behind the code's comments"):
 *   - Each disc mean is refined until it moves by less than the tolerance (about 4x the samples
 *     per halving of its error). Image errors come out far below the per-disc bound: 1e-3 is
 *     several times cheaper than the default 1e-4 and still close to it, while 1e-5 costs
 *     several times the CPU and changes nothing visible in half floats.
 *   - Light maps default to 2048 texels a side (or the material's size when larger). The
 *     bilinear error of a blurred map falls with the square of the texel, so at 2048 it is
 *     below what the image can show.
 *   - Only the texels a pixel reads, directly or under the discs of the layers below, are
 *     propagated, so a 2-layer material is cheap and each further layer costs a region of the
 *     map, which grows with the light-map size.
 *   - Memory: two light maps at a time (the layer above and the current one), one coverage and
 *     one stretch map, 65 bytes per texel whatever the layer count, plus the material maps as
 *     doubles with summed-area tables (16 bytes per channel and texel) and the per-pixel state
 *     of light-map mode.
 */
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "error.h"
#include "nacre/util.h"
#include "ref_lightmap.h"
#include "ref_pixel.h"
#include "ref_pool.h"
#include "ref_scene.h"
#include "ref_shade.h"

#define DEFAULT_SIZE 512
#define DEFAULT_TOLERANCE 1e-4
#define DEFAULT_LIGHTMAP 2048
#define MAX_LIGHTMAP 16384
#define MAX_THREADS 256

/* Units of progress per pixel and layer (a disc mean's worth of samples, roughly). */
#define PIXEL_LAYER_UNITS 200

/* Inverse of a column-major 4x4 by Gauss-Jordan elimination with partial pivoting. */
static bool invert4(const float *mf, double inv[16])
{
    double a[4][8];
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) a[r][c] = mf[c * 4 + r], a[r][c + 4] = r == c;
    for (int c = 0; c < 4; ++c) {
        int p = c;
        for (int r = c + 1; r < 4; ++r)
            if (fabs(a[r][c]) > fabs(a[p][c])) p = r;
        if (a[p][c] == 0) return false;
        for (int k = 0; k < 8; ++k) {
            double t = a[c][k];
            a[c][k] = a[p][k], a[p][k] = t;
        }
        double d = a[c][c];
        for (int k = 0; k < 8; ++k) a[c][k] /= d;
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            double f = a[r][c];
            for (int k = 0; k < 8; ++k) a[r][k] -= f * a[c][k];
        }
    }
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) inv[c * 4 + r] = a[r][c + 4];
    return true;
}

/* The camera as the renderer sets it up; the lights as engine/params/params.c resolves them for
 * both renderers, normalized in double. */
static bool setup_frame(ref_scene *sc, const nacre_frame_desc *f)
{
    float vp[16], eye[3];
    nacre_camera_eval(&f->camera, sc->mesh->bounds_min, sc->mesh->bounds_max, sc->width, sc->height, vp, eye);
    if (!invert4(vp, sc->inv_view_proj)) return false;
    for (int i = 0; i < 3; ++i) sc->eye[i] = eye[i];
    nacre_light lights[NACRE_MAX_LIGHTS];
    sc->light_count = nacre_params_lights(f, lights);
    bool self_shadows = nacre_mesh_can_shadow_itself(sc->mesh);
    for (int i = 0; i < sc->light_count; ++i) {
        const nacre_light *l = &lights[i];
        ref_light *r = &sc->lights[i];
        r->point = l->type == NACRE_LIGHT_POINT;
        for (int a = 0; a < 3; ++a) r->color[a] = (double)l->color[a] * l->intensity;
        if (r->point) {
            for (int a = 0; a < 3; ++a) r->v[a] = l->position[a];
        } else {
            double d[3] = {l->direction[0], l->direction[1], l->direction[2]};
            double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (!(len > 1e-12) || !isfinite(len)) d[0] = d[2] = 0, d[1] = 1, len = 1;
            for (int a = 0; a < 3; ++a) r->v[a] = d[a] / len;
        }
        if (l->shadows != NACRE_SHADOWS_OFF && self_shadows) sc->shadow_mask |= 1u << i;
    }
    double diag = 0;
    for (int a = 0; a < 3; ++a)
        diag += ((double)sc->mesh->bounds_max[a] - sc->mesh->bounds_min[a]) * (sc->mesh->bounds_max[a] - sc->mesh->bounds_min[a]);
    sc->shadow_eps = 1e-5 * sqrt(diag), sc->shadow_far = 4 * sqrt(diag) + 1;
    static atomic_ulong setups;
    sc->shadow_id = atomic_fetch_add(&setups, 1) + 1;
    return true;
}

static void scene_free(ref_scene *sc)
{
    ref_tex_free(&sc->base);
    ref_tex_free(&sc->opacity);
    ref_tex_free(&sc->normal);
    ref_bvh_free(&sc->bvh);
    ref_disc_table_free(&sc->disc);
    free(sc->env_dfg);
}

/* ---- stages ------------------------------------------------------------------------------- */

typedef struct stage_ctx {
    const ref_scene *sc;
    ref_pixel *px;   /* per-pixel state (light-map mode), else NULL */
    float *out;
    const ref_lightmaps *lm;
    int k;
    ref_counters *cnts;
} stage_ctx;

/* Optimized modes (and single layers): every layer of a pixel in one go. */
static void shade_row(void *vctx, int y, int thread)
{
    const stage_ctx *c = vctx;
    const ref_scene *sc = c->sc;
    for (int x = 0; x < sc->width; ++x) {
        ref_pixel px;
        ref_pixel_init(sc, x, y, &px);
        if (px.hit)
            for (int k = 0; k < sc->L; ++k) {
                if (k > 0) ref_pixel_enter(sc, &px, k);
                ref_shade_layer(sc, &px, k, NULL, &c->cnts[thread]);
                ref_pixel_bend(sc, &px, k);
            }
        ref_shade_finish(sc, &px, c->out + 4 * ((size_t)y * sc->width + x));
    }
}

/* Light-map mode: rays and layer 0 (whose light is direct), state kept for the layers below. */
static void init_row(void *vctx, int y, int thread)
{
    const stage_ctx *c = vctx;
    const ref_scene *sc = c->sc;
    for (int x = 0; x < sc->width; ++x) {
        ref_pixel *px = &c->px[(size_t)y * sc->width + x];
        ref_pixel_init(sc, x, y, px);
        if (!px->hit) continue;
        ref_shade_layer(sc, px, 0, NULL, &c->cnts[thread]);
        ref_pixel_bend(sc, px, 0);
    }
}

static void layer_row(void *vctx, int y, int thread)
{
    const stage_ctx *c = vctx;
    const ref_scene *sc = c->sc;
    for (int x = 0; x < sc->width; ++x) {
        ref_pixel *px = &c->px[(size_t)y * sc->width + x];
        if (!px->hit) continue;
        ref_pixel_enter(sc, px, c->k);
        ref_shade_layer(sc, px, c->k, c->lm, &c->cnts[thread]);
        ref_pixel_bend(sc, px, c->k);
    }
}

static void finish_row(void *vctx, int y, int thread)
{
    (void)thread;
    const stage_ctx *c = vctx;
    const ref_scene *sc = c->sc;
    for (int x = 0; x < sc->width; ++x) {
        size_t i = (size_t)y * sc->width + x;
        ref_shade_finish(sc, &c->px[i], c->out + 4 * i);
    }
}

static int online_cpus(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

nacre_result nacre_ref_render(const nacre_ref_desc *desc, nacre_image *out, nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_ref_render: out is NULL");
    memset(out, 0, sizeof *out);
    if (!desc || !desc->material || !desc->mesh)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_ref_render needs a material and a mesh");
    const nacre_material *m = desc->material;
    const nacre_mesh *mesh = desc->mesh;
    if (m->layer_count < 1 || m->layer_count > NACRE_MAX_LAYERS)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material has %d layers (1..%d)", m->layer_count, NACRE_MAX_LAYERS);
    if (mesh->index_count < 3 || mesh->vertex_count < 3 || !mesh->vertices || !mesh->indices)
        return NACRE_ERR(err, NACRE_ERROR_MESH, "mesh \"%s\" has no triangles", mesh->name ? mesh->name : "?");
    /* The reference's light maps live in UV0 (ref_lightmap.c); refuse rather than differ from the GPU. */
    if (m->lighting == NACRE_LIGHTING_LIGHTMAP && mesh->lightmap_uv != NACRE_LIGHTMAP_UV_UV0)
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED,
                         "mesh \"%s\": the reference renders light-map mode only where the light maps use UV0, and "
                         "this mesh's light maps use %s (nacre check --mesh says why); normal-taps and blurred-normal work",
                         mesh->name ? mesh->name : "?", nacre_lightmap_uv_name(mesh->lightmap_uv));
    int w = desc->width > 0 ? desc->width : DEFAULT_SIZE, h = desc->height > 0 ? desc->height : DEFAULT_SIZE;
    if (w > 16384 || h > 16384 || desc->width < 0 || desc->height < 0)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "image size %dx%d is outside 1..16384 on a side", w, h);
    double tol = desc->tolerance != 0 ? desc->tolerance : DEFAULT_TOLERANCE;
    if (!(tol > 0) || !isfinite(tol))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "tolerance %g must be positive", desc->tolerance);
    /* Default: 2048, or the material's own size when that is larger (never coarser than the GPU). */
    int lm_size = desc->lightmap_size != 0 ? desc->lightmap_size
                                           : (m->lightmap_size > DEFAULT_LIGHTMAP ? m->lightmap_size : DEFAULT_LIGHTMAP);
    if (lm_size < 16 || lm_size > MAX_LIGHTMAP)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "reference light-map size %d is outside 16..%d",
                         desc->lightmap_size, MAX_LIGHTMAP);
    if (desc->threads < 0) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "threads %d < 0", desc->threads);
    int threads = desc->threads > 0 ? desc->threads : online_cpus();
    if (threads > MAX_THREADS) threads = MAX_THREADS;
    for (uint32_t i = 0; i < mesh->index_count; ++i)
        if (mesh->indices[i] >= mesh->vertex_count)
            return NACRE_ERR(err, NACRE_ERROR_MESH, "mesh \"%s\": index %u out of range", mesh->name ? mesh->name : "?", i);

    const double t0 = nacre_now_ms();
    ref_scene *sc = calloc(1, sizeof *sc);
    ref_counters *cnts = calloc((size_t)threads, sizeof *cnts);
    ref_pixel *px = NULL;
    ref_lightmaps lm;
    memset(&lm, 0, sizeof lm);
    nacre_result res = NACRE_OK;
    float *img = calloc((size_t)w * h * 4, sizeof *img);
    if (!sc || !cnts || !img) {
        res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for a %dx%d reference", w, h);
        goto done;
    }
    sc->m = m, sc->mesh = mesh, sc->width = w, sc->height = h, sc->L = m->layer_count;
    sc->lighting = m->lighting;
    sc->shadowing = m->interlayer_shadowing;
    sc->interreflection = m->interreflection;
    sc->ggx = m->specular_model == NACRE_SPECULAR_GGX;
    sc->specular = !sc->ggx && m->specular_strength > 0;
    sc->spec_strength = m->specular_strength, sc->spec_power = m->specular_power;
    sc->spec_roughness = m->specular_roughness, sc->spec_metallic = m->specular_metallic;
    for (int c = 0; c < 3; ++c) sc->emission[c] = m->emission[c];
    sc->occlusion_strength = m->occlusion_strength;
    for (int c = 0; c < 3; ++c) sc->ambient[c] = m->ambient[c];
    memcpy(sc->env_sh, desc->frame.env_sh, sizeof sc->env_sh);
    if ((sc->env_spec = desc->frame.env_specular)) {
        sc->env_intensity = desc->frame.env_intensity, sc->env_rotation = desc->frame.env_rotation_deg;
        if (!(sc->env_dfg = malloc((size_t)NACRE_ENV_DFG * NACRE_ENV_DFG * 4 * sizeof(float)))) {
            res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for the split-sum table");
            goto done;
        }
        nacre_env_dfg_table(sc->env_dfg);
    }
    sc->density_mean[0] = mesh->uv_density_mean[0], sc->density_mean[1] = mesh->uv_density_mean[1];
    sc->tol = tol;
    int bi[NACRE_MAX_LAYERS], oi[NACRE_MAX_LAYERS], ni[NACRE_MAX_LAYERS];
    if ((res = ref_tex_load(&sc->base, REF_KIND_BASE, m, bi, &sc->surface_map[REF_KIND_BASE], err))) goto done;
    if ((res = ref_tex_load(&sc->opacity, REF_KIND_OPACITY, m, oi, &sc->surface_map[REF_KIND_OPACITY], err))) goto done;
    if ((res = ref_tex_load(&sc->normal, REF_KIND_NORMAL, m, ni, &sc->surface_map[REF_KIND_NORMAL], err))) goto done;
    nacre_params_layers(m, bi, oi, ni, sc->layers);
    if (!setup_frame(sc, &desc->frame)) {
        res = NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "the camera's view-projection is singular");
        goto done;
    }
    if ((res = ref_bvh_build(&sc->bvh, mesh, err))) goto done;
    if ((res = ref_disc_table_init(&sc->disc, err))) goto done;

    ref_pool pool = {.threads = threads, .progress = desc->progress, .progress_user = desc->progress_user};
    atomic_init(&pool.done_units, 0);
    atomic_init(&pool.cancel, false);
    const uint64_t row_units = (uint64_t)w * PIXEL_LAYER_UNITS;
    stage_ctx st = {.sc = sc, .out = img, .cnts = cnts};
    bool lightmaps = sc->lighting == NACRE_LIGHTING_LIGHTMAP && sc->L > 1;
    bool ok = true;
    if (!lightmaps) {
        pool.total_units = row_units * (uint64_t)h * (uint64_t)sc->L;
        ok = ref_pool_run(&pool, h, shade_row, &st, NULL, row_units * (uint64_t)sc->L);
    } else {
        px = malloc(sizeof *px * (size_t)w * h);
        if (!px) {
            res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for %dx%d pixel states", w, h);
            goto done;
        }
        st.px = px;
        /* The outer map and the marking are cheap next to the propagation; count them at a
         * guess so the bar moves, then re-base once the propagation's cost is known. */
        pool.total_units = (uint64_t)lm_size * lm_size * 2 + (uint64_t)h * w * 8 + row_units * (uint64_t)h * sc->L * 4;
        if ((res = ref_lightmap_outer(sc, &lm, lm_size, &pool, err))) goto done;
        if (!ref_lightmap_mark(sc, &lm, &pool, cnts)) {
            if (atomic_load(&pool.cancel)) goto cancelled;
            res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory marking a %dx%d light map", lm_size, lm_size);
            goto done;
        }
        uint64_t rest = row_units * (uint64_t)h * (uint64_t)sc->L + (uint64_t)h;
        for (int k = 1; k < sc->L; ++k) rest += ref_lightmap_cost(sc, &lm, k);
        pool.total_units = atomic_load(&pool.done_units) + rest;
        st.lm = &lm;
        ok = ref_pool_run(&pool, h, init_row, &st, NULL, row_units);
        for (int k = 1; ok && k < sc->L; ++k) {
            ok = ref_lightmap_propagate(sc, &lm, k, &pool, cnts);
            if (!ok && !atomic_load(&pool.cancel)) {
                res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for a %dx%d light map", lm_size, lm_size);
                goto done;
            }
            st.k = k;
            ok = ok && ref_pool_run(&pool, h, layer_row, &st, NULL, row_units);
            double *t = lm.prev;
            lm.prev = lm.cur, lm.cur = t; /* layer k becomes the one above */
        }
        ok = ok && ref_pool_run(&pool, h, finish_row, &st, NULL, 1);
    }
    if (!ok) goto cancelled;
    if (desc->progress) desc->progress(desc->progress_user, 1.0);
    out->width = w, out->height = h, out->rgba = img;
    img = NULL;
    if (desc->stats) {
        nacre_ref_stats *s = desc->stats;
        memset(s, 0, sizeof *s);
        s->lightmap_size = lightmaps ? lm_size : 0;
        s->threads = threads;
        for (int t = 0; t < threads; ++t) {
            s->disc_integrals += cnts[t].integrals;
            s->disc_samples += cnts[t].samples;
            s->unconverged += cnts[t].unconverged;
        }
        s->seconds = (nacre_now_ms() - t0) / 1e3;
    }
    goto done;
cancelled:
    res = NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "cancelled by the progress callback");
done:
    free(img);
    free(px);
    free(cnts);
    ref_lightmap_free(&lm);
    if (sc) scene_free(sc);
    free(sc);
    return res;
}
