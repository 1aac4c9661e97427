/* The document onto the renderer: a material edit (the panel's sliders, a reloaded file) goes
 * through nacre_renderer_set_material, which rewrites numbers and reads only new or changed
 * textures; a new mesh or image size needs a new renderer, which may start as a normal-taps
 * preview so a picture is up before the light maps are computed. */
#include "apply.h"

#include "nacre/material.h"
#include "nacre/scene.h"

/* The material shown, with light maps as fine as the window's pixels in the default view, as
 * nacre render sizes them (its pictures equal the viewer's screenshots), unless the panel chose
 * a size. */
static nacre_result shown_material(view_doc *d, int width, int height, nacre_material **m, nacre_error *err)
{
    nacre_result r = view_doc_shown_material(d, m, err);
    if (r == NACRE_OK && !d->lightmap_size_chosen && nacre_material_uses_lightmaps(*m))
        (*m)->lightmap_size = nacre_mesh_fit_lightmap(d->mesh, (*m)->layer_count, width, height).side;
    return r;
}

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
    nacre_result r = shown_material(d, width, height, &m, &err);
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

view_apply_step view_apply_plan(nacre_renderer *renderer, view_doc *d, int width, int height, bool preview,
                                bool allow_in_place, nacre_renderer_desc *desc, nacre_material **owned, bool *previewed)
{
    *owned = NULL, *previewed = false;
    d->want_renderer = false;
    if (!d->edit || !d->mesh) return VIEW_APPLY_FAILED;
    nacre_error err = {0};
    nacre_material *m = NULL;
    nacre_result r = shown_material(d, width, height, &m, &err);
    const nacre_stats *s = renderer ? nacre_renderer_stats(renderer) : NULL;
    bool same_target = s && !d->mesh_changed && s->width == width && s->height == height &&
                       s->samples == (d->samples > 1 ? d->samples : 1);
    if (r == NACRE_OK && allow_in_place && same_target && nacre_renderer_takes_in_place(renderer, 0, m)) {
        r = nacre_renderer_set_material(renderer, 0, m, &err);
        nacre_material_destroy(m);
        if (r != NACRE_OK) {
            view_doc_build_failed(d, err.message, true);
            return VIEW_APPLY_FAILED;
        }
        view_doc_build_ok(d);
        return VIEW_APPLY_DONE;
    }
    if (r != NACRE_OK) {
        nacre_material_destroy(m);
        view_doc_build_failed(d, err.message, renderer != NULL);
        return VIEW_APPLY_FAILED;
    }
    /* A new mesh or size starts as the normal-taps preview; an edit of the same one keeps the
     * picture on screen until its own renderer is complete. */
    if (preview && !same_target && m->lighting == NACRE_LIGHTING_LIGHTMAP)
        m->lighting = NACRE_LIGHTING_NORMAL_TAPS, *previewed = true;
    *desc = (nacre_renderer_desc){.material = m, .mesh = d->mesh, .width = width, .height = height,
                                  .samples = d->samples, .lightmap_steps = VIEW_LIGHTMAP_STEPS,
                                  .lightmap_texels = VIEW_LIGHTMAP_TEXELS};
    *owned = m;
    return VIEW_APPLY_BUILD;
}

void view_apply_built(view_doc *d, bool ok, const char *message, bool on_screen)
{
    if (!ok) {
        view_doc_build_failed(d, message, on_screen);
        return;
    }
    view_doc_build_ok(d);
    d->mesh_changed = false;
}
