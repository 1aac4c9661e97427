/* Light maps for the reference (light-map mode), the GPU's passes at a higher resolution:
 *   outer   lightmap.vert/frag: the mesh rasterized in UV space, each texel centre inside a
 *           triangle evaluated there (point-sampled outer normal: the light map's implicit lod
 *           goes to 0 as its resolution grows); the stretch map likewise.
 *   dilate  dilate.comp: the mean of the nearest ring of covered texels, the reach scaled so the
 *           gutter spans the same UV width as 8 texels of the material's own light map.
 *   propagate  propagate.comp with the Poisson taps replaced by the exact disc mean of the
 *           bilinear (clamp-to-edge) layer above times (1 - opacity) at every integration
 *           sample, over the disc mean of the coverage. With propagation "gaussian" the disc
 *           becomes an exact Gaussian of sigma = r/2 per axis (the disc's variance), the same
 *           density-corrected radii: the disc quadrature's equal-area cells mapped onto
 *           equal-mass cells of the Gaussian (ref_gauss_warp, ref_disc.c). Propagation "pyramid" is the same
 *           Gaussian (its pyramid only approximates it), so the GPU is tested against the model.
 * Every read keeps to the chart of the texel it is for (the chart map of engine/mesh/uv_seams.c
 * at this resolution, as seams.glsl does on the GPU): the dilation's rings, the integrals'
 * bilinear reads and the composite's parallax reads. The GPU's pyramid narrows its blur near a
 * seam instead; the reference keeps the Gaussian over the chart's texels, the model.
 * Only the texels some pixel reads, directly or through the discs of the layers below, are
 * propagated: the composite's parallax is known before any light, so those sets are marked
 * first, deepest layer first. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "ref_lightmap.h"
#include "ref_math.h"
#include "ref_pixel.h"
#include "uv_seams.h"

static const double Z[3] = {0, 0, 1};

/* ---- outer light map ---------------------------------------------------------------------- */

/* A gutter texel the dilation fills: held aside until every row is done, since the rings must
 * see only rasterized texels (dilate.comp reads the raw raster). */
typedef struct filled {
    size_t idx;
    double rgb[3], stretch[2];
} filled;

typedef struct outer_ctx {
    const ref_scene *sc;
    ref_lightmaps *lm;     /* prev, cov and stretch receive the raster, then the dilation */
    const int32_t *ids;    /* triangle covering each texel centre, -1 none */
    const uint8_t *blocks; /* per 16x16 block: any texel covered */
    int block_w;
    filled **rows;         /* per row: the gutter texels it fills */
    int *row_count;
    atomic_bool oom;
} outer_ctx;

#define BLOCK 16

static void raster_uv(const ref_scene *sc, int S, int32_t *ids)
{
    const nacre_mesh *m = sc->mesh;
    for (size_t i = 0; i < (size_t)S * S; ++i) ids[i] = -1;
    for (uint32_t t = 0; t < m->index_count / 3; ++t) {
        double x[3], y[3];
        for (int c = 0; c < 3; ++c) {
            const float *uv = m->vertices[m->indices[3 * t + (uint32_t)c]].uv;
            x[c] = uv[0] * (double)S, y[c] = uv[1] * (double)S;
        }
        double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        if (!(fabs(area) > 0)) continue; /* zero UV area: nothing to rasterize */
        double xmin = fmin(x[0], fmin(x[1], x[2])), xmax = fmax(x[0], fmax(x[1], x[2]));
        double ymin = fmin(y[0], fmin(y[1], y[2])), ymax = fmax(y[0], fmax(y[1], y[2]));
        int i0 = (int)fmax(0, ceil(xmin - 0.5)), i1 = (int)fmin(S - 1, floor(xmax - 0.5));
        int j0 = (int)fmax(0, ceil(ymin - 0.5)), j1 = (int)fmin(S - 1, floor(ymax - 0.5));
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                double px = i + 0.5, py = j + 0.5;
                double w0 = ((x[1] - px) * (y[2] - py) - (x[2] - px) * (y[1] - py)) / area;
                double w1 = ((x[2] - px) * (y[0] - py) - (x[0] - px) * (y[2] - py)) / area;
                double w2 = 1.0 - w0 - w1;
                /* Later triangles overwrite earlier ones, as the GPU's raster writes in order. */
                if (w0 >= 0 && w1 >= 0 && w2 >= 0) ids[(size_t)j * S + i] = (int32_t)t;
            }
    }
}

/* One row of the outer light map at texel centres (lightmap.frag). */
static void outer_row(void *vctx, int j, int thread)
{
    (void)thread;
    outer_ctx *o = vctx;
    const ref_scene *sc = o->sc;
    const nacre_mesh *m = sc->mesh;
    const int S = o->lm->S;
    for (int i = 0; i < S; ++i) {
        size_t idx = (size_t)j * S + i;
        int32_t t = o->ids[idx];
        if (t < 0) {
            o->lm->cov[idx] = 0;
            o->lm->prev[3 * idx] = o->lm->prev[3 * idx + 1] = o->lm->prev[3 * idx + 2] = 0;
            if (o->lm->stretch) o->lm->stretch[2 * idx] = o->lm->stretch[2 * idx + 1] = 0;
            continue;
        }
        const nacre_vertex *v[3];
        double x[3], y[3];
        for (int c = 0; c < 3; ++c) {
            v[c] = &m->vertices[m->indices[3 * (uint32_t)t + (uint32_t)c]];
            x[c] = v[c]->uv[0] * (double)S, y[c] = v[c]->uv[1] * (double)S;
        }
        double px = i + 0.5, py = j + 0.5;
        double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        double w[3];
        w[0] = ((x[1] - px) * (y[2] - py) - (x[2] - px) * (y[1] - py)) / area;
        w[1] = ((x[2] - px) * (y[0] - py) - (x[0] - px) * (y[2] - py)) / area;
        w[2] = 1.0 - w[0] - w[1];
        double P[3] = {0, 0, 0}, nrm[3] = {0, 0, 0}, tan[4] = {0, 0, 0, 0}, dens[2] = {0, 0};
        for (int c = 0; c < 3; ++c) {
            for (int a = 0; a < 3; ++a) P[a] += w[c] * v[c]->position[a], nrm[a] += w[c] * v[c]->normal[a];
            for (int a = 0; a < 4; ++a) tan[a] += w[c] * v[c]->tangent[a];
            for (int a = 0; a < 2; ++a) dens[a] += w[c] * v[c]->uv_density[a];
        }
        /* lightmap.frag's frame: Gram-Schmidt tangent, signed bitangent. */
        ref_surface s;
        memset(&s, 0, sizeof s);
        ref_safe_normalize(nrm, Z, s.N);
        double fb[3];
        if (fabs(s.N[0]) < 0.9) fb[0] = 0, fb[1] = s.N[2], fb[2] = -s.N[1];
        else fb[0] = -s.N[2], fb[1] = 0, fb[2] = s.N[0];
        double nt = ref_dot(s.N, tan), tt[3] = {tan[0] - s.N[0] * nt, tan[1] - s.N[1] * nt, tan[2] - s.N[2] * nt};
        ref_safe_normalize(tt, fb, s.T);
        s.B[0] = s.N[1] * s.T[2] - s.N[2] * s.T[1];
        s.B[1] = s.N[2] * s.T[0] - s.N[0] * s.T[2];
        s.B[2] = s.N[0] * s.T[1] - s.N[1] * s.T[0];
        if (tan[3] < 0)
            for (int a = 0; a < 3; ++a) s.B[a] = -s.B[a];
        double n[3], Nw[3], E[3];
        ref_layer_normal(sc, 0, 0, px / S, py / S, 0.0, n);
        ref_to_world(&s, n, Nw);
        double A[3];
        ref_direct_light(sc, Nw, P, E);
        ref_ambient_at(sc, Nw, A);
        for (int c = 0; c < 3; ++c) o->lm->prev[3 * idx + (size_t)c] = A[c] + E[c];
        o->lm->cov[idx] = 1;
        if (o->lm->stretch) o->lm->stretch[2 * idx] = dens[0], o->lm->stretch[2 * idx + 1] = dens[1];
    }
}

/* Any covered texel within the square of half-width g around (i, j)? (block-level test) */
static bool near_coverage(const outer_ctx *o, int i, int j, int g)
{
    const int S = o->lm->S, nb = o->block_w;
    int b0x = (i - g < 0 ? 0 : i - g) / BLOCK, b1x = (i + g >= S ? S - 1 : i + g) / BLOCK;
    int b0y = (j - g < 0 ? 0 : j - g) / BLOCK, b1y = (j + g >= S ? S - 1 : j + g) / BLOCK;
    for (int by = b0y; by <= b1y; ++by)
        for (int bx = b0x; bx <= b1x; ++bx)
            if (o->blocks[by * nb + bx]) return true;
    return false;
}

/* dilate.comp on one row: uncovered texels take the mean of the first ring (Chebyshev
 * distance r = 1 .. gutter) that holds covered texels. */
static void dilate_row(void *vctx, int j, int thread)
{
    (void)thread;
    outer_ctx *o = vctx;
    ref_lightmaps *lm = o->lm;
    const int S = lm->S, G = lm->gutter;
    filled *out = NULL;
    int n_out = 0, cap = 0;
    for (int i = 0; i < S; ++i) {
        size_t idx = (size_t)j * S + i;
        if (lm->cov[idx] || !near_coverage(o, i, j, G)) continue;
        const uint32_t chart = NACRE_CHART_ID(lm->chart[idx]);
        for (int r = 1; r <= G; ++r) {
            double acc[3] = {0, 0, 0}, sacc[2] = {0, 0};
            int n = 0;
            /* dilate.comp: the ring's texels of this texel's chart, else (none there) all of them */
            for (int pass = chart ? 0 : 1; pass < 2 && n == 0; ++pass)
            for (int dy = -r; dy <= r; ++dy) {
                int y = j + dy;
                if (y < 0 || y >= S) continue;
                int step = (dy == -r || dy == r) ? 1 : 2 * r; /* ring only: whole rows at the ends */
                for (int dx = -r; dx <= r; dx += step) {
                    int x = i + dx;
                    if (x < 0 || x >= S) continue;
                    size_t q = (size_t)y * S + x;
                    if (!lm->cov[q] || (pass == 0 && NACRE_CHART_ID(lm->chart[q]) != chart)) continue;
                    for (int c = 0; c < 3; ++c) acc[c] += lm->prev[3 * q + (size_t)c];
                    if (lm->stretch) sacc[0] += lm->stretch[2 * q], sacc[1] += lm->stretch[2 * q + 1];
                    n++;
                }
            }
            if (n == 0) continue;
            if (n_out == cap) {
                cap = cap ? 2 * cap : 64;
                filled *grown = realloc(out, sizeof *out * (size_t)cap);
                if (!grown) {
                    atomic_store(&o->oom, true);
                    break;
                }
                out = grown;
            }
            filled *f = &out[n_out++];
            f->idx = idx;
            for (int c = 0; c < 3; ++c) f->rgb[c] = acc[c] / n;
            f->stretch[0] = sacc[0] / n, f->stretch[1] = sacc[1] / n;
            break;
        }
    }
    o->rows[j] = out;
    o->row_count[j] = n_out;
}

nacre_result ref_lightmap_outer(const ref_scene *sc, ref_lightmaps *lm, int size, ref_pool *pool, nacre_error *err)
{
    memset(lm, 0, sizeof *lm);
    const int S = size;
    const size_t n = (size_t)S * S;
    lm->S = S;
    /* The gutter is 8 texels of the material's light map: the same UV width at any size. */
    lm->gutter = (int)lround(8.0 * S / (sc->m->lightmap_size > 0 ? sc->m->lightmap_size : 512));
    if (lm->gutter < 1) lm->gutter = 1;
    const bool stretch = !sc->mesh->uv_density_uniform;
    outer_ctx o = {.sc = sc, .lm = lm};
    atomic_init(&o.oom, false);
    o.block_w = (S + BLOCK - 1) / BLOCK;
    int32_t *ids = malloc(sizeof *ids * n);
    uint8_t *blocks = calloc((size_t)o.block_w * o.block_w, 1);
    o.rows = calloc((size_t)S, sizeof *o.rows);
    o.row_count = calloc((size_t)S, sizeof *o.row_count);
    lm->cov = malloc(n);
    lm->chart = malloc(sizeof *lm->chart * n);
    lm->prev = malloc(sizeof(double) * 3 * n);
    lm->stretch = stretch ? malloc(sizeof(double) * 2 * n) : NULL;
    nacre_result res = NACRE_OK;
    if (!ids || !blocks || !o.rows || !o.row_count || !lm->cov || !lm->chart || !lm->prev || (stretch && !lm->stretch)) {
        res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for a %dx%d reference light map", S, S);
        goto done;
    }
    /* The light maps are in UV0 here (ref.c), which is the mesh's light-map UV. */
    if ((res = nacre_lm_chart_map(sc->mesh, S, lm->gutter, lm->chart, NULL, err)) != NACRE_OK) goto done;
    raster_uv(sc, S, ids);
    o.ids = ids;
    if (!ref_pool_run(pool, S, outer_row, &o, NULL, (uint64_t)S)) goto cancelled;
    for (int j = 0; j < S; ++j)
        for (int i = 0; i < S; ++i)
            if (lm->cov[(size_t)j * S + i]) blocks[(j / BLOCK) * o.block_w + i / BLOCK] = 1;
    o.blocks = blocks;
    if (!ref_pool_run(pool, S, dilate_row, &o, NULL, (uint64_t)S)) goto cancelled;
    if (atomic_load(&o.oom)) {
        res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory dilating a %dx%d light map", S, S);
        goto done;
    }
    for (int j = 0; j < S; ++j)
        for (int k = 0; k < o.row_count[j]; ++k) {
            const filled *f = &o.rows[j][k];
            memcpy(lm->prev + 3 * f->idx, f->rgb, sizeof f->rgb);
            if (lm->stretch) memcpy(lm->stretch + 2 * f->idx, f->stretch, sizeof f->stretch);
            lm->cov[f->idx] = 1;
        }
    goto done;
cancelled:
    res = NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "cancelled by the progress callback");
done:
    if (o.rows)
        for (int j = 0; j < S; ++j) free(o.rows[j]);
    free(o.rows);
    free(o.row_count);
    free(ids);
    free(blocks);
    return res;
}

/* ---- which texels are needed ------------------------------------------------------------- */

static int clampi(int v, int lo, int hi) { return v < lo ? lo : v > hi ? hi : v; }

static atomic_uint_least32_t *need_of(const ref_lightmaps *lm, int k) { return lm->need + lm->words * (size_t)k; }

static bool needed(const ref_lightmaps *lm, int k, size_t idx)
{
    return (atomic_load_explicit(&need_of(lm, k)[idx >> 5], memory_order_relaxed) >> (idx & 31)) & 1u;
}

/* Marks the 2x2 texels a bilinear read at (u, v) touches. */
static void mark_read(const ref_lightmaps *lm, int k, double u, double v)
{
    const int S = lm->S;
    double x = u * S - 0.5, y = v * S - 0.5;
    if (!(fabs(x) < 1e9 && fabs(y) < 1e9)) x = y = -1;
    int fx = (int)floor(x), fy = (int)floor(y);
    atomic_uint_least32_t *w = need_of(lm, k);
    for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
            size_t idx = (size_t)clampi(fy + b, 0, S - 1) * S + (size_t)clampi(fx + a, 0, S - 1);
            atomic_fetch_or_explicit(&w[idx >> 5], 1u << (idx & 31), memory_order_relaxed);
        }
}

typedef struct mark_ctx {
    const ref_scene *sc;
    const ref_lightmaps *lm;
} mark_ctx;

/* The composite's reads, with the same parallax as ref_shade_layer's loop. */
static void mark_row(void *vctx, int y, int thread)
{
    (void)thread;
    const mark_ctx *c = vctx;
    for (int x = 0; x < c->sc->width; ++x) {
        ref_pixel px;
        ref_pixel_init(c->sc, x, y, &px);
        if (!px.hit) continue;
        for (int k = 1; k < c->sc->L; ++k) {
            ref_pixel_enter(c->sc, &px, k);
            mark_read(c->lm, k, px.uv[0], px.uv[1]);
            double rgb[3], cov;
            ref_lightmap_read(c->lm, c->lm->prev, px.uv[0], px.uv[1], 0, rgb, &cov); /* coverage is every layer's */
            if (!(cov > 1e-3) ||
                ref_lightmap_chart_at(c->lm, px.uv[0], px.uv[1]) != ref_lightmap_chart_at(c->lm, px.s.uv[0], px.s.uv[1]))
                mark_read(c->lm, k, px.s.uv[0], px.s.uv[1]);
            ref_pixel_bend(c->sc, &px, k);
        }
    }
}

/* Disc radius (UV) of a propagation radius r (m) at texel idx. */
static void disc_radius(const ref_scene *sc, const ref_lightmaps *lm, double r, size_t idx, double *ru, double *rv)
{
    double du = lm->stretch ? lm->stretch[2 * idx] : sc->density_mean[0];
    double dv = lm->stretch ? lm->stretch[2 * idx + 1] : sc->density_mean[1];
    *ru = r / ref_safe_density(du);
    *rv = r / ref_safe_density(dv);
}

/* Whether a step is the Gaussian of sigma r/2: "gaussian", and "pyramid" (its approximation). */
static bool is_gaussian(const ref_scene *sc) { return sc->m->propagation != NACRE_PROPAGATION_DISC; }

/* How far, in disc radii r, a propagation step reads: 1 for the disc; for the Gaussian the
 * outermost ring of the finest quadrature level, 2 ln(2 x its ring count) = 2 REF_DISC_LEVELS ln 2
 * squared sigmas out, sigma = r/2. */
static double reach(const ref_scene *sc)
{
    return is_gaussian(sc) ? 0.5 * REF_GAUSS_REACH_SIGMAS : 1.0;
}

/* Layer k's widest and narrowest nonzero propagation radius over the channels (0 if none). */
static double widest_r(const ref_scene *sc, int k)
{
    const double *r = sc->layers[k].light_r;
    return fmax(r[0], fmax(r[1], r[2]));
}
static double narrowest_r(const ref_scene *sc, int k)
{
    double n = 0;
    for (int c = 0; c < 3; ++c)
        if (sc->layers[k].light_r[c] > 0 && !(n > 0 && n <= sc->layers[k].light_r[c])) n = sc->layers[k].light_r[c];
    return n;
}

bool ref_lightmap_mark(const ref_scene *sc, ref_lightmaps *lm, ref_pool *pool, ref_counters *cnt)
{
    (void)cnt;
    const int S = lm->S;
    lm->words = ((size_t)S * S + 31) / 32;
    lm->need = calloc(lm->words * (size_t)sc->L, sizeof *lm->need);
    int32_t *diff = malloc(sizeof *diff * (size_t)(S + 1) * (S + 1));
    if (!lm->need || !diff) {
        free(diff);
        return false;
    }
    mark_ctx c = {sc, lm};
    if (!ref_pool_run(pool, sc->height, mark_row, &c, NULL, (uint64_t)sc->width * 8)) {
        free(diff);
        return false;
    }
    /* Deepest first: layer k's needed texels need the texels of k-1 under their discs (plus
     * one texel for the bilinear reads). */
    for (int k = sc->L - 1; k >= 2; --k) {
        memset(diff, 0, sizeof *diff * (size_t)(S + 1) * (S + 1));
        for (int j = 0; j < S; ++j)
            for (int i = 0; i < S; ++i) {
                size_t idx = (size_t)j * S + i;
                if (!needed(lm, k, idx) || !lm->cov[idx]) continue;
                int hx = 0, hy = 0;
                if (widest_r(sc, k) > 0) {
                    double ru, rv;
                    disc_radius(sc, lm, widest_r(sc, k) * reach(sc), idx, &ru, &rv);
                    hx = (int)fmin(ceil(ru * S) + 1, S), hy = (int)fmin(ceil(rv * S) + 1, S);
                }
                int x0 = clampi(i - hx, 0, S - 1), x1 = clampi(i + hx, 0, S - 1);
                int y0 = clampi(j - hy, 0, S - 1), y1 = clampi(j + hy, 0, S - 1);
                diff[(size_t)y0 * (S + 1) + x0]++;
                diff[(size_t)y0 * (S + 1) + x1 + 1]--;
                diff[(size_t)(y1 + 1) * (S + 1) + x0]--;
                diff[(size_t)(y1 + 1) * (S + 1) + x1 + 1]++;
            }
        atomic_uint_least32_t *w = need_of(lm, k - 1);
        for (int j = 0; j < S; ++j) {
            int32_t run = 0;
            for (int i = 0; i < S; ++i) {
                size_t d = (size_t)j * (S + 1) + i;
                if (j > 0) diff[d] += diff[d - (S + 1)]; /* column prefix, row by row */
                run += diff[d];
                if (run > 0) {
                    size_t idx = (size_t)j * S + i;
                    atomic_fetch_or_explicit(&w[idx >> 5], 1u << (idx & 31), memory_order_relaxed);
                }
            }
        }
    }
    free(diff);
    return true;
}

/* ---- propagation -------------------------------------------------------------------------- */

typedef struct prop_ctx {
    const ref_scene *sc;
    ref_lightmaps *lm;
    int k;
    const ref_tex *alpha_tex; /* layer k-1's opacity source when it is a map, else NULL */
    int alpha_layer;
    int alpha_channel;
    ref_counters *cnts;
    const uint64_t *row_units;
} prop_ctx;

typedef struct prop_point {
    const prop_ctx *p;
    double u, v, ru, rv;
    bool gauss;     /* (px, py) is warped onto the Gaussian of sigma (ru, rv) / 2 */
    uint32_t chart; /* the centre's chart: the only one read (seams.glsl) */
} prop_point;

/* (1 - alpha_j) at uv, the opacity read once, unblurred (propagate.comp's opacity_at). */
static double keep_at(const prop_ctx *p, double u, double v)
{
    const ref_scene *sc = p->sc;
    if (!sc->shadowing) return 1.0;
    const ref_layer *l = &sc->layers[p->k - 1];
    if (!p->alpha_tex) return 1.0 - ref_sat(l->opacity);
    double t[4];
    ref_tex_bilinear(p->alpha_tex, p->alpha_layer, u, v, t);
    return 1.0 - ref_sat(t[p->alpha_channel] * l->opacity);
}

static void prop_fn(const void *ctx, double px, double py, double *out)
{
    const prop_point *q = ctx;
    double g = q->gauss ? 0.5 * ref_gauss_warp(px, py) : 1.0; /* sigma = r/2 */
    double u = q->u + px * g * q->ru, v = q->v + py * g * q->rv, rgb[3], cov;
    ref_lightmap_read(q->p->lm, q->p->lm->prev, u, v, q->chart, rgb, &cov);
    double keep = keep_at(q->p, u, v);
    out[0] = rgb[0] * keep, out[1] = rgb[1] * keep, out[2] = rgb[2] * keep, out[3] = cov;
}

/* Disc radius in units of the integrand's finest detail, which sets the first quadrature level
 * (refinement does the rest): the opacity map's texels; for the outer light map the outer
 * normal map's texels (its light varies no faster), for a blurred one half its own blur
 * radius; never finer than a light-map texel. */
static double prop_extent(const prop_ctx *p, size_t idx, double ru, double rv)
{
    const ref_scene *sc = p->sc;
    const int j = p->k - 1, S = p->lm->S;
    double su = 0, sv = 0;
    if (p->alpha_tex) su = p->alpha_tex->w, sv = p->alpha_tex->h;
    if (j == 0) {
        if (sc->layers[0].normal_map >= 0) su = fmax(su, sc->normal.w), sv = fmax(sv, sc->normal.h);
    } else if (narrowest_r(sc, j) > 0) {
        double bu, bv;
        disc_radius(sc, p->lm, narrowest_r(sc, j), idx, &bu, &bv);
        su = fmax(su, 2.0 / bu), sv = fmax(sv, 2.0 / bv);
    } else {
        su = sv = S; /* an unblurred copy keeps the detail of the map above: assume the finest */
    }
    su = su > 0 ? fmin(su, S) : S / 8.0, sv = sv > 0 ? fmin(sv, S) : S / 8.0;
    return fmax(ru * su, rv * sv);
}

static void prop_row(void *vctx, int j, int thread)
{
    const prop_ctx *p = vctx;
    const ref_scene *sc = p->sc;
    ref_lightmaps *lm = p->lm;
    const int S = lm->S;
    const ref_layer *above = &sc->layers[p->k - 1];
    for (int i = 0; i < S; ++i) {
        size_t idx = (size_t)j * S + i;
        double *dst = lm->cur + 3 * idx;
        dst[0] = dst[1] = dst[2] = 0;
        if (!needed(lm, p->k, idx) || !lm->cov[idx]) continue;
        const double u = (i + 0.5) / S, v = (j + 0.5) / S;
        /* One disc per distinct radius; channel c takes its own channel of its radius' mean. */
        const double *r = sc->layers[p->k].light_r;
        double m[3][4];
        for (int c = 0; c < 3; ++c) {
            int e = 0;
            while (e < c && r[e] != r[c]) ++e;
            if (e < c) {
                memcpy(m[c], m[e], sizeof m[c]);
            } else if (!(r[c] > 0)) {
                /* Zero radius: the centre texel alone (propagate.comp's push flag). */
                double keep = keep_at(p, u, v);
                for (int i = 0; i < 3; ++i) m[c][i] = lm->prev[3 * idx + (size_t)i] * keep;
                m[c][3] = 1;
            } else {
                prop_point q = {p, u, v, 0, 0, is_gaussian(sc), NACRE_CHART_ID(lm->chart[idx])};
                disc_radius(sc, lm, r[c], idx, &q.ru, &q.rv);
                double e = reach(sc);
                ref_disc_mean(&sc->disc, prop_fn, &q, 4, 3, prop_extent(p, idx, q.ru * e, q.rv * e), sc->tol, m[c],
                              &p->cnts[thread]);
            }
        }
        for (int c = 0; c < 3; ++c) dst[c] = (m[c][3] > 0 ? m[c][c] / m[c][3] : 0.0) * above->tint[c];
    }
}

static void alpha_source(const ref_scene *sc, int j, const ref_tex **tex, int *layer, int *channel)
{
    const ref_layer *l = &sc->layers[j];
    *tex = NULL, *layer = 0, *channel = 0;
    if (!l->op_map) return;
    if (l->op_base_alpha && l->base_map >= 0) *tex = &sc->base, *layer = l->base_map, *channel = 3;
    else if (!l->op_base_alpha && l->opacity_map >= 0) *tex = &sc->opacity, *layer = l->opacity_map;
}

/* Estimated integrand evaluations of texel idx (the first two refinement levels). */
static uint64_t texel_cost(const prop_ctx *p, size_t idx)
{
    const double *r = p->sc->layers[p->k].light_r;
    uint64_t u = 1;
    for (int c = 0; c < 3; ++c) {
        bool seen = (c > 0 && r[c] == r[0]) || (c > 1 && r[c] == r[1]);
        if (seen || !(r[c] > 0)) continue;
        double ru, rv;
        disc_radius(p->sc, p->lm, r[c] * reach(p->sc), idx, &ru, &rv);
        double e = fmin(prop_extent(p, idx, ru, rv), 64.0);
        u += 30 + (uint64_t)(8.0 * e * e);
    }
    return u;
}

static uint64_t row_cost(const prop_ctx *p, int j)
{
    const int S = p->lm->S;
    uint64_t u = 0;
    for (int i = 0; i < S; ++i) {
        size_t idx = (size_t)j * S + i;
        if (needed(p->lm, p->k, idx) && p->lm->cov[idx]) u += texel_cost(p, idx);
    }
    return u + 1;
}

uint64_t ref_lightmap_cost(const ref_scene *sc, const ref_lightmaps *lm, int k)
{
    prop_ctx p = {.sc = sc, .lm = (ref_lightmaps *)lm, .k = k};
    alpha_source(sc, k - 1, &p.alpha_tex, &p.alpha_layer, &p.alpha_channel);
    uint64_t u = 0;
    for (int j = 0; j < lm->S; ++j) u += row_cost(&p, j);
    return u;
}

bool ref_lightmap_propagate(const ref_scene *sc, ref_lightmaps *lm, int k, ref_pool *pool, ref_counters *cnts)
{
    const int S = lm->S;
    if (!lm->cur) lm->cur = malloc(sizeof(double) * 3 * (size_t)S * S);
    uint64_t *units = malloc(sizeof *units * (size_t)S);
    if (!lm->cur || !units) {
        free(units);
        return false;
    }
    prop_ctx p = {.sc = sc, .lm = lm, .k = k, .cnts = cnts};
    alpha_source(sc, k - 1, &p.alpha_tex, &p.alpha_layer, &p.alpha_channel);
    for (int j = 0; j < S; ++j) units[j] = row_cost(&p, j);
    bool ok = ref_pool_run(pool, S, prop_row, &p, units, 0);
    free(units);
    return ok;
}
