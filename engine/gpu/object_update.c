/* A new material on an object without rebuilding it (set_material): when the material needs the
 * GPU resources the object has (the same layers, mode, propagation, light-map size, stretch map
 * and pyramid levels), its numbers go into the layer block and the frame constants, pipelines
 * are fetched again only when a specialization constant changed, and only maps whose files
 * changed are read. A slider in the viewer costs a buffer write, not a texture load. */
#include <stdio.h>
#include <string.h>

#include "renderer.h"

/* What decides the targets, views and descriptor sets object.c's build makes. */
static bool same_resources(const nacre_object *a, const nacre_object *b)
{
    if (a->layer_count != b->layer_count || a->lighting != b->lighting || a->use_lightmaps != b->use_lightmaps ||
        a->gaussian != b->gaussian || a->pyramid != b->pyramid || a->lm_size != b->lm_size ||
        a->lm_own_uv != b->lm_own_uv || a->use_stretch != b->use_stretch ||
        a->params.vertex_color != b->params.vertex_color) /* the G-buffer's colour target */
        return false;
    /* The Gaussian's temporary has a layer per light channel. */
    if (a->gaussian && a->spec[NACRE_SC_LIGHT_CHANNELS] != b->spec[NACRE_SC_LIGHT_CHANNELS]) return false;
    /* The pyramid's levels follow the blur radii. */
    if (a->pyramid && (a->pyr_top_max != b->pyr_top_max || memcmp(a->pyr_top, b->pyr_top, sizeof a->pyr_top) != 0))
        return false;
    return true;
}

/* The new state in a copy that shares the object's handles; decided before any file is read.
 * True when it has the object's resources. */
static bool plan_update(nacre_renderer *r, const nacre_object *o, const nacre_material *m, const nacre_mesh *mesh,
                        nacre_object *next)
{
    *next = *o;
    nacre_object_describe(next, m, mesh);
    nacre_textures_plan(m, &next->tex);
    nacre_object_derive(r, next, m, mesh, o->spec[NACRE_SC_LIGHTS]);
    next->spec[NACRE_SC_SEAMS] = o->spec[NACRE_SC_SEAMS]; /* the chart map's, kept in place */
    return same_resources(o, next);
}

bool nacre_object_fits(nacre_renderer *r, const nacre_object *o, const nacre_material *m, const nacre_mesh *mesh)
{
    nacre_object next;
    return nacre_object_check(r, m, mesh, NULL) == NACRE_OK && plan_update(r, o, m, mesh, &next);
}

nacre_result nacre_object_update(nacre_renderer *r, nacre_object *o, const nacre_material *m, const nacre_mesh *mesh,
                                 bool *in_place, nacre_error *err)
{
    *in_place = false;
    nacre_result res = nacre_object_check(r, m, mesh, err);
    if (res != NACRE_OK) return res;
    nacre_object next;
    if (!plan_update(r, o, m, mesh, &next)) return NACRE_OK; /* the caller rebuilds */
    *in_place = true;
    nacre_queue_wait_idle(r->ctx); /* the layer block, the sets and the maps copied from may be in use */
    if ((res = nacre_textures_load(r, m, o->sources, o->source_count, &o->tex, &next.tex, err))) return res;
    bool spec_changed = memcmp(next.spec, o->spec, sizeof o->spec) != 0;
    nacre_object_stats *os = o->stats;
    if (spec_changed) {
        uint32_t pipes = r->stats.pipeline_count;
        nacre_object_stats keep = *os;
        os->pipeline_count = 0; /* the object's list names the pipelines it has */
        if ((res = nacre_object_pipelines(r, &next, err))) {
            *os = keep;
            r->stats.pipeline_count = pipes;
            nacre_textures_destroy(r, &next.tex);
            return res;
        }
        next.p_target = VK_NULL_HANDLE; /* rebuilt for the new variant on the next record */
    }
    bool maps_changed = nacre_textures_changed(&o->tex, &next.tex);
    /* Light maps read the layer block, the propagation pushes, the maps, the variant and the
     * ambient light; the specular constants reach the composite alone. */
    size_t layer_bytes = sizeof(struct GpuLayer) * (size_t)o->layer_count;
    bool lit_changed = maps_changed || spec_changed || memcmp(next.params.gpu, o->params.gpu, layer_bytes) != 0 ||
                       memcmp(next.params.propagate, o->params.propagate, sizeof o->params.propagate) != 0 ||
                       memcmp(next.params.ambient, o->params.ambient, sizeof o->params.ambient) != 0;

    nacre_textures_adopt(&next.tex, &o->tex);
    nacre_textures_destroy(r, &o->tex);
    *o = next;
    if (maps_changed) nacre_object_write_sets(r, o);
    memcpy(o->layer_ssbo.mapped, o->params.gpu, layer_bytes);
    if (lit_changed) o->lightmaps_valid = false;
    o->texture_bytes = nacre_textures_bytes(&o->tex);
    snprintf(os->material, sizeof os->material, "%s", m->name ? m->name : "material");
    return NACRE_OK;
}
