/* The gutter dilation (shaders/dilate.comp.glsl), read back from light map 0: flat UV islands
 * at known texels, each lit evenly (one normal each, a directional light), so every texel the
 * dilation fills must take the value of its nearest island. Checked: the gutter reaches 8 texels
 * (Chebyshev) and no farther; a texel nearer one island takes that island's value, across the
 * 8x8 workgroups' borders and their aprons, at the map's edges and corner, and in a 7-texel gap
 * between two islands lit differently, whose middle texel takes one island's light whole. A coverage rule that grows islands by a texel
 * (conservative rasterization) keeps every check: texels 9 away, and those about as near two
 * islands, are left out. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_util.h"
#include "testlib.h"

#define S 64 /* light-map texels per side */

typedef struct island {
    int x0, y0, x1, y1; /* texels [x0, x1) x [y0, y1) */
    int lit;            /* 0 or 1: which normal */
} island;

/* A crosses the workgroup border x = 8; B is 7 texels right of A; C touches the left edge; D
 * fills the bottom-right corner. */
static const island ISL[4] = {{2, 4, 10, 12, 0}, {17, 4, 25, 12, 1}, {0, 40, 4, 48, 0}, {56, 56, 64, 64, 1}};
static const float NORMAL[2][3] = {{0, 0, 1}, {0.8f, 0, 0.6f}};

/* Chebyshev distance from texel (i, j) to island k's texels. */
static int dist(int i, int j, int k)
{
    const island *s = &ISL[k];
    int dx = i < s->x0 ? s->x0 - i : i >= s->x1 ? i - s->x1 + 1 : 0;
    int dy = j < s->y0 ? s->y0 - j : j >= s->y1 ? j - s->y1 + 1 : 0;
    return dx > dy ? dx : dy;
}

static nacre_mesh *islands_mesh(void)
{
    nacre_mesh *m = calloc(1, sizeof *m);
    nacre_vertex *v = calloc(16, sizeof *v);
    uint32_t *idx = calloc(24, sizeof *idx);
    if (!m || !v || !idx) {
        free(m), free(v), free(idx);
        return NULL;
    }
    for (int k = 0; k < 4; ++k) {
        const island *s = &ISL[k];
        for (int c = 0; c < 4; ++c) {
            nacre_vertex *p = &v[4 * k + c];
            float u = (float)(c & 1 ? s->x1 : s->x0) / S, w = (float)(c & 2 ? s->y1 : s->y0) / S;
            p->position[0] = 0.1f * u, p->position[1] = -0.1f * w;
            memcpy(p->normal, NORMAL[s->lit], sizeof p->normal);
            p->uv[0] = p->lm_uv[0] = u, p->uv[1] = p->lm_uv[1] = w;
            p->tangent[0] = 1, p->tangent[3] = 1;
            p->uv_density[0] = p->uv_density[1] = p->lm_density[0] = p->lm_density[1] = 0.1f;
            p->lm_from_uv[0] = p->lm_from_uv[3] = 1;
        }
        const uint32_t q[6] = {0, 1, 2, 2, 1, 3};
        for (int t = 0; t < 6; ++t) idx[6 * k + t] = 4 * (uint32_t)k + q[t];
    }
    m->name = "islands";
    m->vertices = v, m->vertex_count = 16;
    m->indices = idx, m->index_count = 24;
    m->bounds_min[1] = -0.1f, m->bounds_max[0] = 0.1f;
    m->uv_density_uniform = true;
    m->uv_density_mean[0] = m->uv_density_mean[1] = 0.1f;
    m->lightmap_uv = NACRE_LIGHTMAP_UV_UV0;
    return m;
}

static void test_gutter(nacre_context *ctx)
{
    nacre_mesh *mesh = islands_mesh();
    nacre_material *mat = NULL;
    nacre_error err = {0};
    const char *path =
        nt_write_temp("dilate.json", "{\"nacre\": 1, \"lightmap_size\": 64, \"lighting\": \"lightmap\",\n"
                                     " \"layers\": [{\"base\": [0.8, 0.8, 0.8], \"opacity\": 1},\n"
                                     "             {\"depth\": 0.1, \"base\": [0.5, 0.5, 0.5]}]}\n"); /* two: one has none */
    CHECK_MSG(path && nacre_material_load(path, &mat, &err) == NACRE_OK, "%s", err.message);
    nacre_renderer *r = NULL;
    nacre_image lm = {0};
    nacre_frame_desc fd = {.light_count = 1, .lights[0] = rt_dir_light(60, 50, 1, 1, 1, 1)};
    nacre_result res =
        !mesh || !mat
            ? NACRE_ERROR_INVALID_ARGUMENT
            : nacre_renderer_create(
                  ctx, &(nacre_renderer_desc){.material = mat, .mesh = mesh, .width = 32, .height = 32}, &r, &err);
    if (!res) res = nacre_renderer_render(r, &fd, &err);
    if (!res) res = nacre_renderer_read_lightmap(r, 0, &lm, &err);
    CHECK_MSG(res == NACRE_OK && lm.width == S && lm.height == S, "%s (%dx%d)", err.message, lm.width, lm.height);
    if (res == NACRE_OK && lm.width == S && lm.height == S) {
        const float *px = lm.rgba;
#define AT(i, j) (px + 4 * ((size_t)(j)*S + (size_t)(i)))
        float lit[2] = {AT(5, 8)[0], AT(20, 8)[0]}; /* inside A and B */
        CHECK_MSG(fabsf(lit[0] - lit[1]) > 0.1f && lit[0] > 0 && lit[1] > 0, "premise: islands lit %g and %g", lit[0],
                  lit[1]);
        int alpha_bad = 0, value_bad = 0, checked = 0;
        for (int j = 0; j < S; ++j)
            for (int i = 0; i < S; ++i) {
                int best = 0, d0 = 1 << 20, d1 = 1 << 20; /* nearest and second-nearest distance */
                for (int k = 0; k < 4; ++k) {
                    int d = dist(i, j, k);
                    if (d < d0) d1 = d0, d0 = d, best = k;
                    else if (d < d1) d1 = d;
                }
                const float *t = AT(i, j);
                if (d0 <= 8 && t[3] != 1.0f) alpha_bad++;
                if (d0 >= 10 && t[3] != 0.0f) alpha_bad++;
                /* Clearly nearer one island (by 3: a texel of coverage either way stays so). */
                if (d0 <= 8 && d1 >= d0 + 3) {
                    checked++;
                    if (fabsf(t[0] - lit[ISL[best].lit]) > 1e-3f * lit[ISL[best].lit]) {
                        if (value_bad++ < 5)
                            fprintf(stderr, "  texel (%d, %d): %g, island %d's is %g\n", i, j, t[0], best,
                                    lit[ISL[best].lit]);
                    }
                }
            }
        CHECK_MSG(alpha_bad == 0, "%d texels with the wrong coverage", alpha_bad);
        CHECK_MSG(value_bad == 0 && checked > 1000, "%d of %d texels not their nearest island's value", value_bad,
                  checked);
        /* The gap between A (lit 0) and B (lit 1): each side takes its own island's light. */
        CHECK(fabsf(AT(10, 8)[0] - lit[0]) < 1e-3f && fabsf(AT(11, 8)[0] - lit[0]) < 1e-3f);
        CHECK(fabsf(AT(15, 8)[0] - lit[1]) < 1e-3f && fabsf(AT(16, 8)[0] - lit[1]) < 1e-3f);
        /* The middle of the gap, as near to both: one island's light, not a mean of the two (the
         * chart map gives it one chart, uv_seams.c, and the dilation takes that chart's ring). */
        float mid = AT(13, 8)[0];
        CHECK_MSG(fabsf(mid - lit[0]) < 1e-3f * lit[0] || fabsf(mid - lit[1]) < 1e-3f * lit[1],
                  "gap middle %g, neither island's (%g, %g)", mid, lit[0], lit[1]);
#undef AT
    }
    nacre_image_free(&lm);
    nacre_renderer_destroy(r);
    nacre_material_destroy(mat);
    if (mesh) free(mesh->vertices), free(mesh->indices), free(mesh);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_dilate");
    nacre_context *ctx = rt_context_create();
    NT_RUN_WITH(test_gutter, ctx);
    rt_context_finish(ctx);
    return nt_finish("test_render_dilate");
}
