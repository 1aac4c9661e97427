/* The sweep: which settings are measured, in the order they run (grouped by material and
 * size, so that each reference is rendered or loaded once).
 *
 *   grid   at the main size: light-map mode with every tap count at the material's own light-map
 *          size and every light-map size at 1, 12 and 64 taps; both optimized modes with every
 *          tap count; at the other sizes the material's own settings, the highest and the two
 *          cheapest (1 tap, in light-map mode with 128 light maps and in blurred-normal mode).
 *          Each material's own file's settings and its highest setting (light-map mode, 64
 *          taps, the largest light map, rgba32f) are marked as such. Beside the taps, the
 *          base maps from Gaussian pyramids (base_blur "pyramid"): the own settings so, at every
 *          size; at 1, 4 and 12 taps of every mode and light-map size of the grid; and the
 *          reduced grid's cheapest two.
 *   knob   at the main size: the material's own settings with the other shading path, and
 *          with rgba32f light maps.
 *   family the generated 1..64-layer materials at every size on the compute path, and up to
 *          512x512 on the fragment path (at 1024x1024 its 64 layers are too slow a frame on
 *          lavapipe, where small triangles waste most of each 4x4 shading block;
 *          docs/performance.md has the figures).
 *
 * Left out: normal-taps points whose inner-light loops unroll to more than NT_MAX_UNROLLED
 * normal taps ((layers - 1) x (taps + 1)): lavapipe's shader compiler does not finish them
 * in reasonable time and memory (docs/performance.md has the figures).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"

static const int TAPS_FULL[] = {1, 4, 8, 12, 16, 32, 64};
static const int LM_FULL[] = {128, 256, 512, 1024}, LM_QUICK[] = {64, 128};
enum { NT_MAX_UNROLLED = 500 };
static const int FAMILY[] = {1, 2, 4, 8, 16, 32, 64};

typedef struct plan {
    bench_setting *v;
    int n, cap;
} plan;

static bool same(const bench_setting *a, const bench_setting *b)
{
    return a->material == b->material && a->family_layers == b->family_layers && a->lighting == b->lighting &&
           a->taps == b->taps && a->lm_size == b->lm_size && a->size == b->size && a->path == b->path &&
           a->precision == b->precision && a->base_blur == b->base_blur;
}

/* Adds s unless an identical setting of the same material and size exists; then only its
 * own/highest marks are merged in. */
static bool add(plan *p, bench_setting s)
{
    if (s.lighting != NACRE_LIGHTING_LIGHTMAP) s.lm_size = 0;
    for (int i = 0; i < p->n; ++i)
        if (same(&p->v[i], &s)) {
            p->v[i].is_own |= s.is_own;
            p->v[i].is_highest |= s.is_highest;
            return true;
        }
    if (p->n == p->cap) {
        int cap = p->cap ? 2 * p->cap : 64;
        bench_setting *nv = realloc(p->v, sizeof *nv * (size_t)cap);
        if (!nv) return false;
        p->v = nv, p->cap = cap;
    }
    p->v[p->n++] = s;
    return true;
}

#define LEN(a) ((int)(sizeof(a) / sizeof((a)[0])))

int bench_plan(const bench_config *cfg, nacre_material *const *materials, bench_setting **out)
{
    plan p = {0};
    bool ok = true;
    nacre_shading_path other = cfg->auto_path == NACRE_PATH_COMPUTE ? NACRE_PATH_FRAGMENT : NACRE_PATH_COMPUTE;
    for (int si = 0; si < cfg->size_count && cfg->grid; ++si) {
        int size = cfg->sizes[si];
        bool full = !cfg->quick && size == cfg->main_size;
        const int *lms = cfg->quick ? LM_QUICK : LM_FULL;
        int nl = cfg->quick ? LEN(LM_QUICK) : LEN(LM_FULL);
        for (int mi = 0; mi < cfg->material_count; ++mi) {
            const nacre_material *m = materials[mi];
            bench_setting base = {.group = BENCH_GRID, .material = mi, .size = size, .path = cfg->auto_path,
                                  .precision = NACRE_LIGHTMAP_HALF, .base_blur = m->base_blur};
            /* The material's own settings first. */
            bench_setting own = base;
            own.lighting = m->lighting, own.taps = m->taps, own.lm_size = m->lightmap_size, own.is_own = true;
            ok = ok && add(&p, own);
            if (m->base_blur != NACRE_BASE_BLUR_PYRAMID) { /* and with its base maps from pyramids */
                bench_setting twin = own;
                twin.is_own = false, twin.base_blur = NACRE_BASE_BLUR_PYRAMID;
                ok = ok && add(&p, twin);
            }
            if (full) {
                for (int l = 0; l < NACRE_LIGHTING_COUNT; ++l)
                    for (int t = 0; t < LEN(TAPS_FULL); ++t)
                        for (int k = 0; k < (l == NACRE_LIGHTING_LIGHTMAP ? nl : 1); ++k) {
                            int taps = TAPS_FULL[t];
                            if (l == NACRE_LIGHTING_NORMAL_TAPS && (m->layer_count - 1) * (taps + 1) > NT_MAX_UNROLLED)
                                continue;
                            /* Light-map mode: a cross through the grid, not all of it. */
                            if (l == NACRE_LIGHTING_LIGHTMAP && lms[k] != m->lightmap_size && taps != 1 && taps != 12 &&
                                taps != 64)
                                continue;
                            bench_setting s = base;
                            s.lighting = (nacre_lighting)l, s.taps = taps, s.lm_size = lms[k];
                            ok = ok && add(&p, s);
                            /* The base maps from pyramids beside the taps, where taps still
                             * count (propagation, normal-taps): 1, 4 and 12 of them. */
                            if (taps == 1 || taps == 4 || taps == 12) {
                                s.base_blur = NACRE_BASE_BLUR_PYRAMID;
                                ok = ok && add(&p, s);
                            }
                        }
            } else {
                /* Reduced: the cheapest settings (and, in the quick sweep, one of each mode). */
                bench_setting s = base;
                s.lighting = NACRE_LIGHTING_LIGHTMAP, s.taps = 1, s.lm_size = lms[0];
                ok = ok && add(&p, s);
                s.lighting = NACRE_LIGHTING_BLURRED_NORMAL;
                ok = ok && add(&p, s);
                s.base_blur = NACRE_BASE_BLUR_PYRAMID; /* and the same from pyramids */
                ok = ok && add(&p, s);
                s.lighting = NACRE_LIGHTING_LIGHTMAP;
                ok = ok && add(&p, s);
                s.base_blur = base.base_blur;
                if (cfg->quick) {
                    s.lighting = NACRE_LIGHTING_LIGHTMAP, s.taps = 12, s.lm_size = lms[nl - 1];
                    ok = ok && add(&p, s);
                    s.lighting = NACRE_LIGHTING_NORMAL_TAPS, s.taps = 4;
                    ok = ok && add(&p, s);
                }
            }
            bench_setting hi = base;
            hi.lighting = NACRE_LIGHTING_LIGHTMAP, hi.taps = 64, hi.lm_size = lms[nl - 1];
            hi.precision = NACRE_LIGHTMAP_FLOAT, hi.is_highest = true;
            ok = ok && add(&p, hi);
            if (size == cfg->main_size) {
                bench_setting k1 = own;
                k1.group = BENCH_KNOB, k1.is_own = false, k1.path = other;
                ok = ok && add(&p, k1);
                if (own.lighting == NACRE_LIGHTING_LIGHTMAP) {
                    bench_setting k2 = own;
                    k2.group = BENCH_KNOB, k2.is_own = false, k2.precision = NACRE_LIGHTMAP_FLOAT;
                    ok = ok && add(&p, k2);
                }
            }
        }
    }
    for (int si = 0; si < cfg->size_count && cfg->family; ++si)
        for (int li = 0; li < LEN(FAMILY); ++li)
            for (int path = NACRE_PATH_FRAGMENT; path <= NACRE_PATH_COMPUTE; ++path) {
                /* In the quick sweep the compute path gets only the ends of the range. */
                if (cfg->quick && path == NACRE_PATH_COMPUTE && li != 0 && li != LEN(FAMILY) - 1) continue;
                if (!cfg->quick && path == NACRE_PATH_FRAGMENT && cfg->sizes[si] > 512) continue;
                bench_setting s = {.group = BENCH_FAMILY, .material = -1, .family_layers = FAMILY[li],
                                   .lighting = NACRE_LIGHTING_LIGHTMAP, .taps = 12, .lm_size = cfg->quick ? 64 : 256,
                                   .size = cfg->sizes[si], .path = (nacre_shading_path)path,
                                   .precision = NACRE_LIGHTMAP_HALF};
                ok = ok && add(&p, s);
            }
    if (!ok) {
        free(p.v);
        *out = NULL;
        return -1;
    }
    *out = p.v;
    return p.n;
}

void bench_setting_label(const bench_setting *s, const char *material, char *buf, size_t len)
{
    char lm[24] = "";
    if (s->lighting == NACRE_LIGHTING_LIGHTMAP) snprintf(lm, sizeof lm, " lm=%d", s->lm_size);
    snprintf(buf, len, "%s %s taps=%d%s%s %s%s %dx%d", material, nacre_lighting_name(s->lighting), s->taps, lm,
             s->base_blur == NACRE_BASE_BLUR_PYRAMID ? " pyramid" : "", s->path == NACRE_PATH_COMPUTE ? "compute" : "fragment",
             s->precision == NACRE_LIGHTMAP_FLOAT ? " f32" : "", s->size, s->size);
}
