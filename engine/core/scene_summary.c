/* scene_summary.c - nacre_scene_summary, the lines `nacre check SCENE` prints: the scene, each
 * object (mesh, material and where it came from, light map, glTF textures), lights, camera and
 * what was approximated. */
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>

#include "error.h"
#include "nacre/scene.h"

typedef struct sbuf {
    char *buf;
    size_t cap, pos; /* pos counts what would have been written, like snprintf */
} sbuf;

static void sb(sbuf *b, const char *fmt, ...) NACRE_PRINTF(2, 3);
static void sb(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    bool room = b->buf && b->pos < b->cap;
    int n = vsnprintf(room ? b->buf + b->pos : NULL, room ? b->cap - b->pos : 0, fmt, ap);
    va_end(ap);
    if (n > 0) b->pos += (size_t)n;
}

int nacre_scene_summary(const nacre_scene *s, char *buf, size_t len)
{
    sbuf b = {buf, len, 0};
    if (buf && len) buf[0] = '\0';
    if (!s) return 0;
    uint64_t tris = 0;
    for (uint32_t i = 0; i < s->object_count; i++) tris += s->objects[i].mesh->index_count / 3;
    sb(&b, "scene \"%s\": %u object%s, %llu triangles, bounds [%.3g %.3g %.3g] .. [%.3g %.3g %.3g] m\n",
       s->path ? s->path : "", s->object_count, s->object_count == 1 ? "" : "s", (unsigned long long)tris,
       s->bounds_min[0], s->bounds_min[1], s->bounds_min[2], s->bounds_max[0], s->bounds_max[1], s->bounds_max[2]);
    for (uint32_t i = 0; i < s->object_count; i++) {
        const nacre_scene_object *o = &s->objects[i];
        const nacre_material *m = o->material;
        const nacre_mesh *mesh = o->mesh;
        sb(&b, "  %u %s: %u vertices, %u triangles; material \"%s\" (%s), %d layer%s, %s", i, o->name,
           mesh->vertex_count, mesh->index_count / 3, m->name ? m->name : "",
           o->material_from_gltf ? "from the glTF's PBR values" : m->path ? m->path : "in memory", m->layer_count,
           m->layer_count == 1 ? "" : "s", nacre_lighting_name(m->lighting));
        if (m->lighting == NACRE_LIGHTING_LIGHTMAP)
            sb(&b, "; light map %dx%d on %s%s%s", m->lightmap_size, m->lightmap_size, nacre_lightmap_uv_name(mesh->lightmap_uv),
               mesh->lightmap_uv == NACRE_LIGHTMAP_UV_NONE ? ": " : "", mesh->lightmap_problem);
        for (uint32_t t = 0; t < o->texture_count; t++)
            sb(&b, "%s%s = %s", t ? ", " : "; ", o->textures[t].name, o->textures[t].path ? o->textures[t].path : "embedded");
        sb(&b, "\n");
    }
    if (!s->has_lights) sb(&b, "  lights: the default light\n");
    for (int i = 0; s->has_lights && i < s->frame.light_count; i++) {
        const nacre_light *L = &s->frame.lights[i];
        if (L->type == NACRE_LIGHT_POINT)
            sb(&b, "  light %d: point at [%.3g %.3g %.3g]", i, L->position[0], L->position[1], L->position[2]);
        else
            sb(&b, "  light %d: directional towards [%.3g %.3g %.3g]", i, L->direction[0], L->direction[1], L->direction[2]);
        sb(&b, ", colour [%.3g %.3g %.3g], intensity %g\n", L->color[0], L->color[1], L->color[2], L->intensity);
    }
    const nacre_camera *c = &s->frame.camera;
    if (!s->has_camera) sb(&b, "  camera: the default orbit\n");
    else if (c->placed)
        sb(&b, "  camera: placed at [%.3g %.3g %.3g] looking at [%.3g %.3g %.3g], fov %g\n", c->eye[0], c->eye[1], c->eye[2],
           c->at[0], c->at[1], c->at[2], c->fov_deg > 0 ? c->fov_deg : 35.0);
    else
        sb(&b, "  camera: orbit yaw %g pitch %g distance %g fov %g\n", c->yaw_deg, c->pitch_deg, c->distance,
           c->fov_deg > 0 ? c->fov_deg : 35.0);
    if (s->notes[0]) sb(&b, "  notes:\n%s", s->notes);
    return b.pos > INT_MAX ? INT_MAX : (int)b.pos;
}
