/* The document onto the renderer: a material edit (the panel's sliders, a reloaded file) goes
 * through nacre_renderer_set_material, which rewrites numbers and reads only new or changed
 * textures; a new mesh or image size needs a new renderer, which may start as a normal-taps
 * preview so a picture is up before the light maps are computed. */
#include "apply.h"

#include "nacre/material.h"
#include "nacre/scene.h"

bool view_apply(nacre_context *ctx, nacre_renderer **renderer, view_doc *d, int width, int height, bool *replaced)
{
    return view_apply_preview(ctx, renderer, d, width, height, replaced, NULL);
}

bool view_apply_preview(nacre_context *ctx, nacre_renderer **renderer, view_doc *d, int width, int height,
                        bool *replaced, bool *previewed)
{
    *replaced = false;
    if (previewed) *previewed = false;
    d->want_renderer = false;
    if (!d->edit || !d->mesh) return false;
    nacre_error err = {0};
    nacre_material *m = NULL;
    nacre_result r = view_doc_shown_material(d, &m, &err);
    /* Light maps as fine as the window's pixels in the default view, as nacre render sizes them
     * (its pictures equal the viewer's screenshots), unless the panel chose a size. */
    if (r == NACRE_OK && !d->lightmap_size_chosen && nacre_material_uses_lightmaps(m))
        m->lightmap_size = nacre_mesh_fit_lightmap(d->mesh, m->layer_count, width, height).side;
    const nacre_stats *s = *renderer ? nacre_renderer_stats(*renderer) : NULL;
    bool in_place = s && !d->mesh_changed && s->width == width && s->height == height &&
                    s->samples == (d->samples > 1 ? d->samples : 1);
    nacre_renderer *nr = NULL;
    if (r == NACRE_OK && in_place) {
        r = nacre_renderer_set_material(*renderer, 0, m, &err);
    } else if (r == NACRE_OK) {
        /* The preview: no light maps to wait for; the next apply puts them in place. */
        if (previewed && m->lighting == NACRE_LIGHTING_LIGHTMAP)
            m->lighting = NACRE_LIGHTING_NORMAL_TAPS, *previewed = true;
        nacre_renderer_desc desc = {.material = m, .mesh = d->mesh, .width = width, .height = height,
                                    .samples = d->samples, .lightmap_steps = VIEW_LIGHTMAP_STEPS,
                                    .lightmap_texels = VIEW_LIGHTMAP_TEXELS};
        r = nacre_renderer_create(ctx, &desc, &nr, &err);
    }
    nacre_material_destroy(m);
    if (r != NACRE_OK) {
        view_doc_build_failed(d, err.message, *renderer != NULL);
        return false;
    }
    view_doc_build_ok(d);
    if (!in_place) {
        nacre_renderer_destroy(*renderer); /* waits for the queue the copies use too, so none still reads it */
        *renderer = nr;
        *replaced = true;
        d->mesh_changed = false;
    }
    return true;
}
