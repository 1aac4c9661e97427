/* Light-map passes in bands (nacre_renderer_desc.lightmap_texels): with staging, a pass over a
 * large light map is split into bands of rows, each at most lightmap_texels texels and one step
 * of the build, so a 2048^2 pass is spread over frames like the passes themselves. The bands
 * start on workgroup rows (8) and a compute band is its rows of the whole dispatch
 * (vkCmdDispatchBase), a raster band the whole draw under a scissor, so every texel is computed
 * exactly as in the whole pass: the final picture is the one-frame build's bit for bit. A pass
 * that reads what an earlier sweep wrote (the Gaussian's v after its u, the pyramid's read
 * after its levels) runs that sweep's bands after all of the earlier one's. */
#include "renderer.h"

enum { BAND_ALIGN = 8 }; /* the light-map programs' workgroup rows */

/* Rows per band: whole passes without a budget. */
static uint32_t band_rows(const nacre_renderer *r, const nacre_object *o)
{
    uint32_t lm = (uint32_t)o->lm_size;
    if (!r->lightmap_steps || !r->lightmap_texels || lm == 0) return lm;
    uint32_t rows = r->lightmap_texels / lm / BAND_ALIGN * BAND_ALIGN;
    return rows < BAND_ALIGN ? BAND_ALIGN : rows < lm ? rows : lm;
}

static int band_count(const nacre_renderer *r, const nacre_object *o)
{
    uint32_t rows = band_rows(r, o), lm = (uint32_t)o->lm_size;
    return rows ? (int)((lm + rows - 1) / rows) : 1;
}

/* Sweeps of a propagation: the Gaussian's u and v; the pyramid's level 0, its levels above
 * (small: one part), its read. */
int nacre_band_sweeps(const nacre_object *o) { return o->gaussian ? 2 : o->pyramid ? 3 : 1; }

static int pass_parts(const nacre_renderer *r, const nacre_object *o, int pass)
{
    int bands = band_count(r, o);
    if (pass > o->layer_count) return 1; /* the copy into the shown maps */
    if (bands == 1 || pass <= 1) return bands;
    return o->pyramid ? 2 * bands + 1 : nacre_band_sweeps(o) * bands;
}

int nacre_lightmap_step_count(const nacre_renderer *r, const nacre_object *o)
{
    if (!o->use_lightmaps) return 0;
    int passes = o->layer_count + 1 + (r->lightmap_steps ? 1 : 0), n = 0;
    for (int p = 0; p < passes; ++p) n += pass_parts(r, o, p);
    return n;
}

nacre_band nacre_band_of_step(const nacre_renderer *r, const nacre_object *o, int step)
{
    int pass = 0, parts;
    while ((parts = pass_parts(r, o, pass)) <= step) step -= parts, ++pass;
    nacre_band b = {.pass = pass, .sweep = -1, .y0 = 0, .rows = (uint32_t)o->lm_size};
    int bands = band_count(r, o);
    if (parts == 1) return b; /* the whole pass, every sweep */
    int band = step;
    if (pass > 1) {
        b.sweep = step / bands, band = step % bands;
        if (o->pyramid && step >= bands) { /* level 0's bands, the levels above, the read's bands */
            b.sweep = step == bands ? 1 : 2;
            band = step == bands ? -1 : step - bands - 1;
        }
    }
    if (band >= 0) {
        uint32_t rows = band_rows(r, o);
        b.y0 = (uint32_t)band * rows;
        b.rows = b.y0 + rows <= (uint32_t)o->lm_size ? rows : (uint32_t)o->lm_size - b.y0;
    }
    return b;
}
