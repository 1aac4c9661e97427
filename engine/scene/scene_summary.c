/* scene_summary.c - nacre_scene_summary, the lines `nacre check SCENE` prints: the scene, each
 * object (mesh, material and where it came from, light map, glTF textures), lights, camera and
 * what was approximated. */
#include "nacre/scene.h"
#include "summary_buf.h"

int nacre_scene_summary(const nacre_scene *s, char *buf, size_t len)
{
    nacre_sbuf b = {buf, len, 0};
    if (buf && len) buf[0] = '\0';
    if (!s) return 0;
    uint64_t tris = 0;
    for (uint32_t i = 0; i < s->object_count; i++) tris += s->objects[i].mesh->index_count / 3;
    nacre_sb_printf(&b, "scene \"%s\": %u object%s, %llu triangles, bounds [%.3g %.3g %.3g] .. [%.3g %.3g %.3g] m\n",
       s->path ? s->path : "", s->object_count, s->object_count == 1 ? "" : "s", (unsigned long long)tris,
       s->bounds_min[0], s->bounds_min[1], s->bounds_min[2], s->bounds_max[0], s->bounds_max[1], s->bounds_max[2]);
    for (uint32_t i = 0; i < s->object_count; i++) {
        const nacre_scene_object *o = &s->objects[i];
        const nacre_material *m = o->material;
        const nacre_mesh *mesh = o->mesh;
        nacre_sb_printf(&b, "  %u %s: %u vertices, %u triangles; material \"%s\" (%s), %d layer%s, %s", i, o->name,
           mesh->vertex_count, mesh->index_count / 3, m->name ? m->name : "",
           o->material_from_gltf ? "from the glTF's PBR values" : m->path ? m->path : "in memory", m->layer_count,
           m->layer_count == 1 ? "" : "s", nacre_lighting_name(m->lighting));
        if (nacre_material_uses_lightmaps(m))
            nacre_sb_printf(&b, "; light map %dx%d on %s%s%s", m->lightmap_size, m->lightmap_size, nacre_lightmap_uv_name(mesh->lightmap_uv),
               mesh->lightmap_uv == NACRE_LIGHTMAP_UV_NONE ? ": " : "", mesh->lightmap_problem);
        for (uint32_t t = 0; t < o->texture_count; t++)
            nacre_sb_printf(&b, "%s%s = %s", t ? ", " : "; ", o->textures[t].name, o->textures[t].path ? o->textures[t].path : "embedded");
        nacre_sb_printf(&b, "\n");
    }
    if (!s->has_lights) nacre_sb_printf(&b, "  lights: the default light\n");
    for (int i = 0; s->has_lights && i < s->frame.light_count; i++) {
        const nacre_light *L = &s->frame.lights[i];
        if (L->type == NACRE_LIGHT_POINT)
            nacre_sb_printf(&b, "  light %d: point at [%.3g %.3g %.3g]", i, L->position[0], L->position[1], L->position[2]);
        else
            nacre_sb_printf(&b, "  light %d: directional towards [%.3g %.3g %.3g]", i, L->direction[0], L->direction[1], L->direction[2]);
        nacre_sb_printf(&b, ", colour [%.3g %.3g %.3g], intensity %g\n", L->color[0], L->color[1], L->color[2], L->intensity);
    }
    const nacre_camera *c = &s->frame.camera;
    if (!s->has_camera) nacre_sb_printf(&b, "  camera: the default orbit\n");
    else if (c->placed)
        nacre_sb_printf(&b, "  camera: placed at [%.3g %.3g %.3g] looking at [%.3g %.3g %.3g], fov %g\n", c->eye[0], c->eye[1], c->eye[2],
           c->at[0], c->at[1], c->at[2], c->fov_deg > 0 ? c->fov_deg : 35.0);
    else
        nacre_sb_printf(&b, "  camera: orbit yaw %g pitch %g distance %g fov %g\n", c->yaw_deg, c->pitch_deg, c->distance,
           c->fov_deg > 0 ? c->fov_deg : 35.0);
    if (s->notes[0]) nacre_sb_printf(&b, "  notes:\n%s", s->notes);
    return nacre_sb_length(&b);
}
