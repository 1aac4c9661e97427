/* scene_build.c - a scene_desc loaded into a nacre_scene (scene_internal.h): each entry's mesh
 * (a built-in shape, or a glTF file split by material) placed by its transform, its material
 * (bound, from the glTF's NACRE_materials_layered extension, or made from the PBR values), the
 * glTF images its gltf: names take, its light-map size; then the lights and camera (the file's,
 * else the first glTF's). Failures are "scene:line:col: message" at the entry that caused them,
 * or the material file's own located message. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "mesh_build.h"
#include "scene_internal.h"
#include "text_file.h"

#define PI 3.14159265358979323846

void scene_note(nacre_scene *s, const char *fmt, ...)
{
    size_t n = strlen(s->notes);
    if (n + 2 >= sizeof s->notes) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->notes + n, sizeof s->notes - n - 1, fmt, ap);
    va_end(ap);
    strcat(s->notes, "\n");
}

/* What the loader carries from one entry to the next. */
typedef struct builder {
    json_doc *d;
    const char *base_dir;
    nacre_scene *s;
    uint64_t triangles;
    bool gltf_lights_taken, gltf_camera_taken;
    double default_density;
    bool density_set; /* the scene file's own texel_density */
} builder;

/* M = T * Rz * Ry * Rx * S, column-major: rotations about X, then Y, then Z (fixed axes). */
static void entry_matrix(const scene_entry *e, double M[16])
{
    double c[3], s[3];
    for (int k = 0; k < 3; k++) c[k] = cos(e->rotate[k] * PI / 180.0), s[k] = sin(e->rotate[k] * PI / 180.0);
    const double R[9] = {/* columns of Rz * Ry * Rx */
                         c[1] * c[2], c[1] * s[2], -s[1],
                         s[0] * s[1] * c[2] - c[0] * s[2], s[0] * s[1] * s[2] + c[0] * c[2], s[0] * c[1],
                         c[0] * s[1] * c[2] + s[0] * s[2], c[0] * s[1] * s[2] - s[0] * c[2], c[0] * c[1]};
    memset(M, 0, 16 * sizeof *M);
    for (int col = 0; col < 3; col++)
        for (int r = 0; r < 3; r++) M[col * 4 + r] = R[col * 3 + r] * e->scale[col];
    for (int r = 0; r < 3; r++) M[12 + r] = e->translate[r];
    M[15] = 1.0;
}

static void xform_point(const double M[16], const float in[3], float out[3])
{
    float o[3];
    for (int r = 0; r < 3; r++) o[r] = (float)(M[r] * in[0] + M[4 + r] * in[1] + M[8 + r] * in[2] + M[12 + r]);
    memcpy(out, o, sizeof o);
}

static void xform_dir(const double M[16], const float in[3], float out[3])
{
    double o[3], len = 0;
    for (int r = 0; r < 3; r++) o[r] = M[r] * in[0] + M[4 + r] * in[1] + M[8 + r] * in[2], len += o[r] * o[r];
    len = sqrt(len);
    for (int r = 0; r < 3; r++) out[r] = (float)(len > 0 ? o[r] / len : o[r]);
}

static const char *base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

/* A material file named in the scene (or a glTF), loaded; a file that cannot be read is an
 * error at `off` in the scene, a broken one the material's own located message. */
static nacre_result load_material(builder *b, const char *dir, const char *rel, size_t off, nacre_material **out)
{
    char *path = nacre_resolve_path(dir, rel);
    if (!path) return json_oom(b->d);
    nacre_error err = {0};
    nacre_result r = nacre_material_load(path, out, &err);
    free(path);
    if (r == NACRE_ERROR_IO) return json_error(b->d, off, "material \"%s\": %s", rel, err.message);
    if (r && b->d->err) *b->d->err = err;
    return r;
}

static nacre_result new_object(builder *b, uint32_t entry, size_t off, nacre_scene_object **out)
{
    nacre_scene *s = b->s;
    if (s->object_count >= NACRE_SCENE_MAX_PARTS)
        return json_error(b->d, off, "too many scene objects: more than %d after splitting glTF files by material",
                          NACRE_SCENE_MAX_PARTS);
    nacre_scene_object *n = realloc(s->objects, (s->object_count + 1) * sizeof *n);
    if (!n) return json_oom(b->d);
    s->objects = n;
    nacre_scene_object *o = &n[s->object_count++];
    *o = (nacre_scene_object){.entry = entry, .loc = json_loc(b->d, off)};
    *out = o;
    return NACRE_OK;
}

/* The light-map size from the world area (nacre_lightmap_side); where the density is the
 * default, nacre_scene_fit_lightmaps sets it later from a picture's default view. */
static nacre_result finish_object(builder *b, const scene_entry *e, nacre_scene_object *o)
{
    o->texel_density = (float)(e->has_density ? e->density : b->default_density);
    b->triangles += o->mesh->index_count / 3;
    if (b->triangles > NACRE_SCENE_MAX_TRIANGLES)
        return json_error(b->d, e->off, "too many triangles: more than %u over all objects", NACRE_SCENE_MAX_TRIANGLES);
    o->texel_budget = !e->has_density && !b->density_set;
    if (o->texel_density > 0)
        o->material->lightmap_size = nacre_lightmap_side(nacre_mesh_area(o->mesh), o->texel_density);
    return NACRE_OK;
}

static nacre_result add_builtin(builder *b, const scene_entry *e, uint32_t index)
{
    nacre_material *m = NULL;
    nacre_result r = load_material(b, b->base_dir, e->material, e->material_off, &m);
    if (r) return r;
    if (nacre_material_uses_gltf(m)) {
        nacre_material_destroy(m);
        return json_error(b->d, e->material_off, "material \"%s\" takes maps from a glTF material (\"gltf:...\"), but "
                                                 "built-in mesh \"%s\" has none",
                          e->material, e->mesh);
    }
    nacre_scene_object *o = NULL;
    if ((r = new_object(b, index, e->off, &o))) {
        nacre_material_destroy(m);
        return r;
    }
    o->material = m;
    double M[16];
    entry_matrix(e, M);
    nacre_error err = {0};
    if ((r = nacre_mesh_builtin_xform(e->mesh, M, &o->mesh, &err)))
        return json_error(b->d, e->mesh_off, "mesh \"%s\": %s", e->mesh, err.message);
    if (!(o->name = strdup(e->mesh))) return json_oom(b->d);
    return finish_object(b, e, o);
}

/* "glTF material 1 ('Skin') of models/body.glb", for messages. */
static void describe(const nacre_io_gltf_scene *g, int mi, const char *mesh, char *buf, size_t len)
{
    if (mi < 0) snprintf(buf, len, "the primitives without a material of %s", mesh);
    else if (g->materials[mi].name[0]) snprintf(buf, len, "glTF material %d ('%s') of %s", mi, g->materials[mi].name, mesh);
    else snprintf(buf, len, "glTF material %d of %s", mi, mesh);
}

/* The material of one glTF group: the entry's, bound by name, the glTF's extension, or its PBR values. */
/* The name a scene file binds glTF material mi by, and the name shown for it: its own name, or
 * "#mi" when it has none (a "#N" binding also takes a named one by index). */
static void binding_name(const nacre_io_gltf_scene *g, int mi, char *buf, size_t len)
{
    if (g->materials[mi].name[0]) snprintf(buf, len, "%s", g->materials[mi].name);
    else snprintf(buf, len, "#%d", mi);
}

static bool binds(const char *binding, const nacre_io_gltf_scene *g, int mi)
{
    char index[16];
    snprintf(index, sizeof index, "#%d", mi);
    return !strcmp(binding, index) || (g->materials[mi].name[0] && !strcmp(binding, g->materials[mi].name));
}

static nacre_result group_material(builder *b, const scene_entry *e, const nacre_io_gltf_scene *g, int mi,
                                   const char *gltf_path, const char *obj_name, nacre_scene_object *o)
{
    const nacre_io_gltf_material *gm = mi >= 0 ? &g->materials[mi] : NULL;
    if (e->material) return load_material(b, b->base_dir, e->material, e->material_off, &o->material);
    for (int i = 0; gm && i < e->binding_count; i++)
        if (binds(e->bindings[i].name, g, mi))
            return load_material(b, b->base_dir, e->bindings[i].path, e->bindings[i].path_off, &o->material);
    if (gm && gm->layered) {
        nacre_error err = {0};
        nacre_result r = nacre_material_load(gm->layered, &o->material, &err);
        if (r == NACRE_ERROR_IO) {
            char what[300];
            describe(g, mi, gltf_path, what, sizeof what);
            return json_error(b->d, e->mesh_off, "%s: NACRE_materials_layered: %s", what, err.message);
        }
        if (r && b->d->err) *b->d->err = err;
        return r;
    }
    o->material_from_gltf = true;
    if (!(o->material = scene_pbr_material(gm, obj_name))) return json_oom(b->d);
    return NACRE_OK;
}

static nacre_result check_bindings(builder *b, const scene_entry *e, const nacre_io_gltf_scene *g)
{
    for (int i = 0; i < e->binding_count; i++) {
        bool found = false;
        for (uint32_t m = 0; m < g->material_count && !found; m++) found = binds(e->bindings[i].name, g, (int)m);
        if (found) continue;
        char names[400] = "";
        size_t o = 0;
        for (uint32_t m = 0; m < g->material_count && o < sizeof names; m++) {
            char shown[200];
            binding_name(g, (int)m, shown, sizeof shown);
            int n = snprintf(names + o, sizeof names - o, "%s\"%s\"", m ? ", " : "", shown);
            if (n > 0) o += (size_t)n;
        }
        return json_error(b->d, e->bindings[i].off, "glTF material \"%s\" is not in %s (it has %s)", e->bindings[i].name,
                          e->mesh, g->material_count ? names : "no materials");
    }
    return NACRE_OK;
}

/* The first glTF's lights and camera stand in for the scene file's, placed by the entry. */
static void take_gltf_frame(builder *b, const scene_entry *e, const nacre_io_gltf_scene *g, const double M[16])
{
    nacre_scene *s = b->s;
    if (!b->gltf_lights_taken && g->light_count) {
        b->gltf_lights_taken = true;
        for (uint32_t i = 0; i < g->light_count; i++) {
            const nacre_io_gltf_light *L = &g->lights[i];
            if (!(L->intensity > 0) || !(L->color[0] + L->color[1] + L->color[2] > 0)) {
                scene_note(s, "%s: light %u is dark (intensity or colour 0), left out", e->mesh, i);
                continue;
            }
            if (s->frame.light_count >= NACRE_MAX_LIGHTS) {
                scene_note(s, "%s: light %u left out (at most %d lights)", e->mesh, i, NACRE_MAX_LIGHTS);
                continue;
            }
            nacre_light *o = &s->frame.lights[s->frame.light_count++];
            *o = (nacre_light){.type = L->type == NACRE_IO_LIGHT_DIRECTIONAL ? NACRE_LIGHT_DIRECTIONAL : NACRE_LIGHT_POINT,
                               .intensity = L->intensity};
            memcpy(o->color, L->color, sizeof o->color);
            xform_point(M, L->position, o->position);
            xform_dir(M, L->direction, o->direction);
            if (L->type == NACRE_IO_LIGHT_SPOT) scene_note(s, "%s: spot light %u drawn as a point light", e->mesh, i);
        }
        s->has_lights = s->frame.light_count > 0;
    }
    if (g->orthographic_cameras) scene_note(s, "%s: orthographic camera left out", e->mesh);
    if (!b->gltf_camera_taken && g->has_camera) {
        b->gltf_camera_taken = true;
        s->has_camera = true;
        s->frame.camera = (nacre_camera){.placed = true, .fov_deg = g->camera_yfov_deg};
        xform_point(M, g->camera_eye, s->frame.camera.eye);
        xform_point(M, g->camera_at, s->frame.camera.at);
    }
}

static nacre_result add_gltf(builder *b, const scene_entry *e, uint32_t index)
{
    json_doc *d = b->d;
    char *path = nacre_resolve_path(b->base_dir, e->mesh);
    if (!path) return json_oom(d);
    struct stat st;
    if (stat(path, &st) != 0) {
        /* The reason as stat gives it: a symlink loop or a denied directory is not "no such file". */
        int why = errno;
        free(path);
        if (why == ENOENT) return json_error(d, e->mesh_off, "mesh \"%s\": no such file", e->mesh);
        return json_error(d, e->mesh_off, "mesh \"%s\": %s%s", e->mesh, strerror(why),
                          why == ELOOP ? " (a symbolic link loop)" : "");
    }
    nacre_io_gltf_scene g;
    char msg[NACRE_ERROR_MESSAGE_MAX - 200];
    if (nacre_io_gltf_scene_load(path, &g, msg, sizeof msg) != 0) {
        free(path);
        return json_error(d, e->mesh_off, "%s", msg);
    }
    double M[16];
    entry_matrix(e, M);
    nacre_result r = check_bindings(b, e, &g);
    for (uint32_t gi = 0; !r && gi < g.group_count; gi++) {
        nacre_io_gltf_group *grp = &g.groups[gi];
        const nacre_io_gltf_material *gm = grp->material >= 0 ? &g.materials[grp->material] : NULL;
        char name[300], what[300];
        char bound[200] = "";
        if (gm) binding_name(&g, grp->material, bound, sizeof bound);
        if (!gm) snprintf(name, sizeof name, "%s/(no material)", base_name(e->mesh));
        else snprintf(name, sizeof name, "%s/%s", base_name(e->mesh), bound); /* the name a binding takes */
        describe(&g, grp->material, e->mesh, what, sizeof what);
        nacre_scene_object *o = NULL;
        if ((r = new_object(b, index, e->off, &o))) break;
        if (!(o->name = strdup(name)) || (gm && !(o->gltf_material = strdup(bound))) || !(o->mesh_path = strdup(path)))
            r = json_oom(d);
        o->gltf_group = grp->material;
        memcpy(o->placement, M, sizeof o->placement);
        if (!r) r = group_material(b, e, &g, grp->material, e->mesh, name, o);
        if (!r) r = scene_gltf_textures(d, e->off, what, gm, o, &grp->mesh);
        nacre_error err = {0};
        if (!r && nacre_mesh_from_io(name, path, &grp->mesh, M, &o->mesh, &err))
            r = json_error(d, e->mesh_off, "%s", err.message);
        if (!r) r = finish_object(b, e, o);
    }
    if (!r) take_gltf_frame(b, e, &g, M);
    nacre_io_gltf_scene_free(&g);
    free(path);
    return r;
}

/* The environment's map, read and projected into the frame's SH terms (docs/lookdev.md). */
static nacre_result load_environment(builder *b, const scene_desc *desc)
{
    char *path = nacre_resolve_path(b->base_dir, desc->env_map);
    if (!path) return json_oom(b->d);
    nacre_image img = {0};
    nacre_error err = {0};
    nacre_result r = nacre_image_read(path, &img, &err);
    if (r == NACRE_OK)
        r = nacre_env_irradiance_sh(&img, desc->env_intensity, desc->env_rotation, b->s->frame.env_sh, &err);
    if (r == NACRE_OK) r = nacre_env_specular_make(&img, &b->s->env_specular, &err);
    nacre_image_free(&img);
    if (r) {
        free(path);
        return json_error(b->d, desc->env_off, "environment \"%s\": %s", desc->env_map, err.message);
    }
    b->s->env_map = path;
    b->s->has_environment = true;
    b->s->frame.env_specular = &b->s->env_specular;
    b->s->frame.env_intensity = (float)desc->env_intensity, b->s->frame.env_rotation_deg = (float)desc->env_rotation;
    return NACRE_OK;
}

nacre_result scene_build(json_doc *d, const scene_desc *desc, const char *base_dir, nacre_scene *s)
{
    /* The scene file's lights and camera win over the glTF's, which are then not looked at. */
    builder b = {.d = d, .base_dir = base_dir, .s = s, .default_density = desc->density,
                 .density_set = desc->has_density,
                 .gltf_lights_taken = desc->has_lights, .gltf_camera_taken = desc->has_camera};
    nacre_result r = NACRE_OK;
    for (int i = 0; i < desc->entry_count && !r; i++) {
        const scene_entry *e = &desc->entries[i];
        r = nacre_mesh_is_builtin(e->mesh) ? add_builtin(&b, e, (uint32_t)i) : add_gltf(&b, e, (uint32_t)i);
    }
    if (r) return r;
    if (desc->has_lights) {
        s->has_lights = true;
        s->frame.light_count = desc->light_count;
        memcpy(s->frame.lights, desc->lights, sizeof desc->lights);
    }
    if (desc->has_camera) {
        s->has_camera = true;
        s->frame.camera = desc->camera;
    }
    if (desc->env_map && (r = load_environment(&b, desc))) return r;
    s->has_tonemap = desc->has_tonemap, s->tonemap = desc->tonemap;
    s->has_exposure = desc->has_exposure, s->exposure = (float)desc->exposure;
    s->has_background = desc->has_background, s->background = desc->background;
    for (int k = 0; k < 3; k++) s->bounds_min[k] = INFINITY, s->bounds_max[k] = -INFINITY;
    for (uint32_t i = 0; i < s->object_count; i++)
        for (int k = 0; k < 3; k++) {
            s->bounds_min[k] = fminf(s->bounds_min[k], s->objects[i].mesh->bounds_min[k]);
            s->bounds_max[k] = fmaxf(s->bounds_max[k], s->objects[i].mesh->bounds_max[k]);
        }
    return NACRE_OK;
}
