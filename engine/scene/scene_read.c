/* scene_read.c - the scene file's JSON walked into a scene_desc (scene_internal.h): every key,
 * type and range of docs/scenes.md, errors at the value as "file:line:col: message". Nothing is
 * opened here; scene_build.c loads what the description names. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "scene_internal.h"

/* The keys of one object kind, in slot order (json_members_once). */
static const char *const top_keys[] = {"nacre_scene", "objects", "lights", "camera", "texel_density",
                                       "tonemap", "exposure", "environment", "background", NULL};
static const char *const entry_keys[] = {"mesh", "material", "materials", "translate", "rotate",
                                         "scale", "texel_density", NULL};
static const char *const light_keys[] = {"type", "direction", "yaw", "pitch", "position", "color", "intensity", "shadows", NULL};
static const char *const camera_keys[] = {"yaw", "pitch", "distance", "fov", "target", "eye", "at", NULL};
static const char *const env_keys[] = {"map", "intensity", "rotation", NULL};

#define COORD_MAX 1e6    /* metres, for positions and offsets */
#define DENSITY_MAX 65536.0
#define EXPOSURE_MAX 20.0 /* EV either way: 2^20 is past any HDR's range */

/* The next member's slot in keys (an unknown or repeated key is an error at the key). */
static nacre_result member_slot(json_doc *d, json_members *m, int ki, const char *const *keys, const char *noun,
                                int *slot)
{
    char *name = json_decode(d, ki);
    if (!name) return json_oom(d);
    *slot = -1;
    for (int i = 0; keys[i]; i++)
        if (!strcmp(name, keys[i])) *slot = i;
    nacre_result r;
    if (*slot < 0) {
        char shown[96];
        r = json_error(d, json_off(d, ki), "unknown %s key \"%s\"", noun, json_show(name, strlen(name), shown, sizeof shown));
    } else {
        r = json_members_once(m, d, *slot, ki, keys[*slot]);
    }
    free(name);
    return r;
}

/* An object's members in order, each key's slot in `keys` (an unknown or repeated key is an
 * error at the key), with which slots were given and where. */
typedef struct member_walk {
    json_members m;
    int ki, vi, slot;
    bool has[8];
    size_t at[8]; /* offset of the key of each slot given */
} member_walk;

static void walk_begin(member_walk *w, json_doc *d, int obj)
{
    *w = (member_walk){0};
    json_members_begin(&w->m, d, obj);
}

/* The next member in w->slot and w->vi; false at the end, or with *r set on a bad key. */
static bool walk_next(member_walk *w, json_doc *d, const char *const *keys, const char *noun, nacre_result *r)
{
    if (!json_members_next(&w->m, d, &w->ki, &w->vi)) return false;
    if ((*r = member_slot(d, &w->m, w->ki, keys, noun, &w->slot))) return false;
    w->has[w->slot] = true;
    w->at[w->slot] = json_off(d, w->ki);
    return true;
}

static nacre_result expect_kind(json_doc *d, int vi, json_kind want, const char *what)
{
    json_kind k = json_kind_of(d, vi);
    if (k == want) return NACRE_OK;
    return json_error(d, json_off(d, vi), "expected %s, got %s", what, json_kind_name(k));
}

/* [x, y, z], each in [lo, hi]. */
static nacre_result read_vec3(json_doc *d, int vi, const char *label, double lo, double hi, double out[3])
{
    json_kind k = json_kind_of(d, vi);
    if (k != JSON_ARRAY || json_size(d, vi) != 3)
        return json_error(d, json_off(d, vi), "\"%s\" must be an array of 3 numbers", label);
    for (int i = 0; i < 3; i++) {
        nacre_result r = json_number_in(d, vi + 1 + i, label, lo, hi, &out[i]);
        if (r) return r;
    }
    return NACRE_OK;
}

static nacre_result read_vec3f(json_doc *d, int vi, const char *label, double lo, double hi, float out[3])
{
    double v[3];
    nacre_result r = read_vec3(d, vi, label, lo, hi, v);
    for (int i = 0; !r && i < 3; i++) out[i] = (float)v[i];
    return r;
}

static nacre_result read_float(json_doc *d, int vi, const char *label, double lo, double hi, float *out)
{
    double v;
    nacre_result r = json_number_in(d, vi, label, lo, hi, &v);
    if (!r) *out = (float)v;
    return r;
}

/* "materials": { "glTF material name": "file.json", ... } */
static nacre_result read_bindings(json_doc *d, int vi, scene_entry *e)
{
    nacre_result r = expect_kind(d, vi, JSON_OBJECT, "an object of glTF material names and material files");
    if (r) return r;
    int n = json_size(d, vi);
    if (n == 0) return json_error(d, json_off(d, vi), "\"materials\" is empty");
    if (!(e->bindings = calloc((size_t)n, sizeof *e->bindings))) return json_oom(d);
    json_members m;
    json_members_begin(&m, d, vi);
    int ki, mv;
    while (json_members_next(&m, d, &ki, &mv)) {
        scene_binding *b = &e->bindings[e->binding_count++];
        b->off = json_off(d, ki);
        b->path_off = json_off(d, mv);
        if (!(b->name = json_decode(d, ki))) return json_oom(d);
        for (int j = 0; j < e->binding_count - 1; j++)
            if (!strcmp(e->bindings[j].name, b->name))
                return json_error(d, b->off, "glTF material \"%s\" is bound twice", b->name);
        if ((r = json_string(d, mv, &b->path))) return r;
        if (!*b->path) return json_error(d, b->path_off, "empty material path");
    }
    return NACRE_OK;
}

static nacre_result read_entry(json_doc *d, int obj, scene_entry *e)
{
    nacre_result r = expect_kind(d, obj, JSON_OBJECT, "an object entry");
    if (r) return r;
    e->off = json_off(d, obj);
    for (int i = 0; i < 3; i++) e->scale[i] = 1.0;
    json_members m;
    json_members_begin(&m, d, obj);
    int ki, vi, slot;
    while (json_members_next(&m, d, &ki, &vi)) {
        if ((r = member_slot(d, &m, ki, entry_keys, "object", &slot))) return r;
        size_t off = json_off(d, vi);
        switch (slot) {
        case 0:
            e->mesh_off = off;
            if ((r = json_string(d, vi, &e->mesh))) return r;
            break;
        case 1:
            e->material_off = off;
            if ((r = json_string(d, vi, &e->material))) return r;
            if (!*e->material) return json_error(d, off, "empty material path");
            break;
        case 2:
            e->materials_off = json_off(d, ki);
            if ((r = read_bindings(d, vi, e))) return r;
            break;
        case 3: r = read_vec3(d, vi, "translate", -COORD_MAX, COORD_MAX, e->translate); break;
        case 4: r = read_vec3(d, vi, "rotate", -360, 360, e->rotate); break;
        case 5:
            /* A negative component mirrors the object (mesh_xform.c); 0 would flatten it. */
            if (json_kind_of(d, vi) == JSON_NUMBER) {
                r = json_number_in(d, vi, "scale", -1e6, 1e6, &e->scale[0]);
                e->scale[1] = e->scale[2] = e->scale[0];
            } else if (json_kind_of(d, vi) == JSON_ARRAY) {
                r = read_vec3(d, vi, "scale", -1e6, 1e6, e->scale);
            } else {
                r = json_error(d, off, "expected a number or an [x, y, z] array, got %s",
                               json_kind_name(json_kind_of(d, vi)));
            }
            for (int i = 0; !r && i < 3; i++)
                if (!(fabs(e->scale[i]) >= 1e-6))
                    r = json_error(d, json_off(d, vi), "\"scale\" must be at least 1e-6 either way, got %g (0 would "
                                                     "flatten the object; a negative scale mirrors it)",
                                   e->scale[i]);
            break;
        case 6:
            e->has_density = true;
            r = json_number_in(d, vi, "texel_density", 0, DENSITY_MAX, &e->density);
            break;
        }
        if (r) return r;
    }
    if (!e->mesh) return json_error(d, e->off, "missing required key \"mesh\"");
    if (!*e->mesh) return json_error(d, e->mesh_off, "empty mesh name");
    if (e->material && e->bindings)
        return json_error(d, e->materials_off, "an object takes \"material\" (one for all) or \"materials\" (by glTF "
                                               "material name), not both");
    if (nacre_mesh_is_builtin(e->mesh)) {
        if (e->bindings)
            return json_error(d, e->materials_off, "\"materials\" binds glTF materials, which built-in mesh \"%s\" "
                                                   "does not have; use \"material\"", e->mesh);
        if (!e->material) return json_error(d, e->off, "built-in mesh \"%s\" needs a \"material\"", e->mesh);
    } else {
        size_t n = strlen(e->mesh);
        bool gltf = (n > 5 && !strcasecmp(e->mesh + n - 5, ".gltf")) || (n > 4 && !strcasecmp(e->mesh + n - 4, ".glb"));
        if (!gltf) {
            char shown[96];
            return json_error(d, e->mesh_off, "\"mesh\" must be a built-in mesh (sphere, plane, cube, heart) or a "
                                              ".gltf/.glb file, got \"%s\"",
                              json_show(e->mesh, n, shown, sizeof shown));
        }
    }
    return NACRE_OK;
}

/* One element of an array of the scene file (element e, the i-th of n) read into o. */
typedef nacre_result (*read_item)(json_doc *d, int e, int i, int n, scene_desc *o);

/* The array at vi (`kind`, of NOUN): refused when empty (`empty` says why) or longer than max,
 * else each element read by item, in order, until one fails. */
static nacre_result read_array(json_doc *d, int vi, const char *kind, const char *noun, const char *empty, int max,
                               read_item item, scene_desc *o)
{
    nacre_result r = expect_kind(d, vi, JSON_ARRAY, kind);
    if (r) return r;
    int n = json_size(d, vi);
    if (n == 0) return json_error(d, json_off(d, vi), "%s", empty);
    if (n > max) return json_error(d, json_off(d, vi), "too many %s: %d (the maximum is %d)", noun, n, max);
    for (int i = 0, e = vi + 1; i < n && !r; i++, e = json_skip(d, e)) r = item(d, e, i, n, o);
    return r;
}

/* entry_count counts the entry being read, so scene_desc_free frees what it holds on failure. */
static nacre_result object_item(json_doc *d, int e, int i, int n, scene_desc *o)
{
    if (i == 0 && !(o->entries = calloc((size_t)n, sizeof *o->entries))) return json_oom(d);
    o->entry_count = i + 1;
    return read_entry(d, e, &o->entries[i]);
}

static nacre_result read_light(json_doc *d, int obj, nacre_light *L)
{
    nacre_result r = expect_kind(d, obj, JSON_OBJECT, "a light object");
    if (r) return r;
    *L = (nacre_light){.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1};
    double v[3];
    float yaw = 0, pitch = 0;
    member_walk w;
    walk_begin(&w, d, obj);
    while (walk_next(&w, d, light_keys, "light", &r)) {
        int vi = w.vi;
        switch (w.slot) {
        case 0: {
            char *t = NULL;
            if ((r = json_string(d, vi, &t))) return r;
            bool point = !strcmp(t, "point"), dir = !strcmp(t, "directional");
            free(t);
            if (!point && !dir)
                return json_error(d, json_off(d, vi), "\"type\" must be one of \"directional\", \"point\"");
            L->type = point ? NACRE_LIGHT_POINT : NACRE_LIGHT_DIRECTIONAL;
            break;
        }
        case 1:
            if ((r = read_vec3(d, vi, "direction", -COORD_MAX, COORD_MAX, v))) return r;
            if (!(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > 0))
                return json_error(d, json_off(d, vi), "\"direction\" must not be zero");
            for (int k = 0; k < 3; k++) L->direction[k] = (float)v[k];
            break;
        case 2: r = read_float(d, vi, "yaw", -360, 360, &yaw); break;
        case 3: r = read_float(d, vi, "pitch", -90, 90, &pitch); break;
        case 4: r = read_vec3f(d, vi, "position", -COORD_MAX, COORD_MAX, L->position); break;
        case 5:
            if ((r = read_vec3f(d, vi, "color", 0, 1000, L->color))) return r;
            if (!(L->color[0] + L->color[1] + L->color[2] > 0))
                return json_error(d, json_off(d, vi), "\"color\" must not be black (leave the light out)");
            break;
        case 6:
            if ((r = read_float(d, vi, "intensity", 0, 1e6, &L->intensity))) return r;
            if (!(L->intensity > 0))
                return json_error(d, json_off(d, vi), "\"intensity\" must be above 0 (leave the light out)");
            break;
        case 7: /* shadow maps (docs/lookdev.md); absent: on */
            if ((r = expect_kind(d, vi, JSON_BOOL, "\"shadows\": true or false"))) return r;
            L->shadows = json_is_true(d, vi) ? NACRE_SHADOWS_ON : NACRE_SHADOWS_OFF;
            break;
        }
        if (r) return r;
    }
    if (r) return r;
    if (L->type == NACRE_LIGHT_POINT) {
        for (int k = 1; k <= 3; k++)
            if (w.has[k]) return json_error(d, w.at[k], "a point light has a \"position\", not \"%s\"", light_keys[k]);
        if (!w.has[4]) return json_error(d, json_off(d, obj), "a point light needs a \"position\"");
        return NACRE_OK;
    }
    if (w.has[4])
        return json_error(d, w.at[4], "a directional light has a \"direction\" or \"yaw\"/\"pitch\", not \"position\"");
    if (w.has[1] && (w.has[2] || w.has[3]))
        return json_error(d, w.at[w.has[2] ? 2 : 3], "give \"direction\" or \"yaw\"/\"pitch\", not both");
    if (!w.has[1] && !w.has[2] && !w.has[3])
        return json_error(d, json_off(d, obj), "a directional light needs a \"direction\" or \"yaw\"/\"pitch\"");
    if (!w.has[1]) nacre_light_direction(yaw, pitch, L->direction);
    return NACRE_OK;
}

static nacre_result light_item(json_doc *d, int e, int i, int n, scene_desc *o)
{
    (void)n;
    o->has_lights = true;
    o->light_count = i + 1;
    return read_light(d, e, &o->lights[i]);
}

static nacre_result read_camera(json_doc *d, int obj, nacre_camera *c)
{
    nacre_result r = expect_kind(d, obj, JSON_OBJECT, "a camera object");
    if (r) return r;
    *c = (nacre_camera){0};
    member_walk w;
    walk_begin(&w, d, obj);
    while (walk_next(&w, d, camera_keys, "camera", &r)) {
        int vi = w.vi;
        switch (w.slot) {
        case 0: r = read_float(d, vi, "yaw", -360, 360, &c->yaw_deg); break;
        case 1: r = read_float(d, vi, "pitch", -90, 90, &c->pitch_deg); break;
        case 2: r = read_float(d, vi, "distance", 0, COORD_MAX, &c->distance); break;
        case 3: r = read_float(d, vi, "fov", 1, 179, &c->fov_deg); break;
        case 4: r = read_vec3f(d, vi, "target", -COORD_MAX, COORD_MAX, c->target); break;
        case 5: r = read_vec3f(d, vi, "eye", -COORD_MAX, COORD_MAX, c->eye); break;
        case 6: r = read_vec3f(d, vi, "at", -COORD_MAX, COORD_MAX, c->at); break;
        }
        if (r) return r;
    }
    if (r) return r;
    if (w.has[5] || w.has[6]) {
        if (!w.has[5] || !w.has[6])
            return json_error(d, w.at[w.has[5] ? 5 : 6], "a placed camera needs both \"eye\" and \"at\"");
        for (int k = 0; k < 5; k++)
            if (w.has[k] && k != 3)
                return json_error(d, w.at[k], "\"%s\" is for the orbit camera; a placed camera (\"eye\", \"at\") takes "
                                            "only \"fov\"",
                                  camera_keys[k]);
        if (c->eye[0] == c->at[0] && c->eye[1] == c->at[1] && c->eye[2] == c->at[2])
            return json_error(d, w.at[6], "\"at\" must differ from \"eye\"");
        c->placed = true;
    }
    return NACRE_OK;
}

/* The version first: a newer file's other keys may mean nothing to this reader. */
static nacre_result check_version(json_doc *d)
{
    json_members m;
    json_members_begin(&m, d, 0);
    int ki, vi;
    while (json_members_next(&m, d, &ki, &vi)) {
        char *name = json_decode(d, ki);
        if (!name) return json_oom(d);
        bool is_version = !strcmp(name, top_keys[0]);
        free(name);
        if (!is_version) continue;
        int v;
        nacre_result r = json_int(d, vi, top_keys[0], &v);
        if (r) return r;
        if (v != SCENE_FORMAT_VERSION) {
            char raw[64];
            return json_error(d, json_off(d, vi), "unsupported scene format version %s (this build reads version %d)",
                              json_raw(d, vi, raw, sizeof raw), SCENE_FORMAT_VERSION);
        }
        return NACRE_OK;
    }
    return json_error(d, json_off(d, 0), "missing required key \"%s\"", top_keys[0]);
}

/* "environment": {"map": FILE, "intensity": X, "rotation": DEG}; the map is read by scene_build. */
static nacre_result read_environment(json_doc *d, int obj, scene_desc *o)
{
    nacre_result r = expect_kind(d, obj, JSON_OBJECT, "an environment object");
    if (r) return r;
    o->env_intensity = 1;
    member_walk w;
    walk_begin(&w, d, obj);
    while (walk_next(&w, d, env_keys, "environment", &r)) {
        switch (w.slot) {
        case 0:
            o->env_off = json_off(d, w.vi);
            r = json_string(d, w.vi, &o->env_map);
            break;
        case 1: r = json_number_in(d, w.vi, "intensity", 0, 1e6, &o->env_intensity); break;
        case 2: r = json_number_in(d, w.vi, "rotation", -36000, 36000, &o->env_rotation); break;
        }
        if (r) return r;
    }
    if (r) return r;
    if (!w.has[0]) return json_error(d, json_off(d, obj), "an environment needs a \"map\" (an .exr or .hdr file)");
    return NACRE_OK;
}

/* "tonemap": one of nacre_tonemap's names (the display transform of a PNG, docs/lookdev.md). */
static nacre_result read_tonemap(json_doc *d, int vi, scene_desc *o)
{
    char *name = NULL;
    nacre_result r = json_string(d, vi, &name);
    if (r) return r;
    o->has_tonemap = nacre_tonemap_from_name(name, &o->tonemap);
    char shown[64];
    if (!o->has_tonemap)
        r = json_error(d, json_off(d, vi), "\"tonemap\" is none, neutral, aces or agx, not \"%s\"",
                       json_show(name, strlen(name), shown, sizeof shown));
    free(name);
    return r;
}

/* "background": "env", "transparent" or [r, g, b] (linear, 0 or more), as nacre render's
 * --background; "env" needs the scene's "environment" (checked once every key is read). */
static nacre_result read_background(json_doc *d, int vi, scene_desc *o)
{
    o->has_background = true, o->background_off = json_off(d, vi);
    json_kind k = json_kind_of(d, vi);
    if (k == JSON_ARRAY) {
        o->background.kind = NACRE_BACKGROUND_COLOR;
        return read_vec3f(d, vi, "background", 0, 1e6, o->background.color);
    }
    if (k != JSON_STRING)
        return json_error(d, o->background_off, "\"background\" is \"env\", \"transparent\" or [r, g, b], not %s",
                          json_kind_name(k));
    char *name = NULL, shown[64];
    nacre_result r = json_string(d, vi, &name);
    if (r) return r;
    if (!strcmp(name, "env")) o->background.kind = NACRE_BACKGROUND_ENV;
    else if (!strcmp(name, "transparent")) o->background.kind = NACRE_BACKGROUND_TRANSPARENT;
    else
        r = json_error(d, o->background_off, "\"background\" is \"env\", \"transparent\" or [r, g, b], not \"%s\"",
                       json_show(name, strlen(name), shown, sizeof shown));
    free(name);
    return r;
}

nacre_result scene_read(json_doc *d, scene_desc *o)
{
    memset(o, 0, sizeof *o);
    o->density = NACRE_SCENE_TEXEL_DENSITY;
    nacre_result r = expect_kind(d, 0, JSON_OBJECT, "a scene object at the top level");
    if (r || (r = check_version(d))) return r;
    json_members m;
    json_members_begin(&m, d, 0);
    int ki, vi, slot;
    while (json_members_next(&m, d, &ki, &vi)) {
        if ((r = member_slot(d, &m, ki, top_keys, "scene", &slot))) return r;
        switch (slot) {
        case 1:
            r = read_array(d, vi, "an array of objects", "objects",
                           "\"objects\" is empty (at least 1 object is required)", NACRE_SCENE_MAX_OBJECTS, object_item, o);
            break;
        case 2:
            r = read_array(d, vi, "an array of lights", "lights",
                           "\"lights\" is empty (leave it out for the glTF's or the default light)", NACRE_MAX_LIGHTS,
                           light_item, o);
            break;
        case 3:
            o->has_camera = true;
            r = read_camera(d, vi, &o->camera);
            break;
        case 4:
            o->has_density = true;
            r = json_number_in(d, vi, "texel_density", 0, DENSITY_MAX, &o->density);
            break;
        case 5: r = read_tonemap(d, vi, o); break;
        case 6:
            o->has_exposure = true;
            r = json_number_in(d, vi, "exposure", -EXPOSURE_MAX, EXPOSURE_MAX, &o->exposure);
            break;
        case 7: r = read_environment(d, vi, o); break;
        case 8: r = read_background(d, vi, o); break;
        default: break; /* the version, checked first */
        }
        if (r) return r;
    }
    if (!o->entries) return json_error(d, json_off(d, 0), "missing required key \"objects\"");
    if (o->has_background && o->background.kind == NACRE_BACKGROUND_ENV && !o->env_map)
        return json_error(d, o->background_off, "\"background\": \"env\" needs the scene's \"environment\"");
    return NACRE_OK;
}

void scene_desc_free(scene_desc *o)
{
    for (int i = 0; o->entries && i < o->entry_count; i++) {
        scene_entry *e = &o->entries[i];
        free(e->mesh);
        free(e->material);
        for (int j = 0; j < e->binding_count; j++) {
            free(e->bindings[j].name);
            free(e->bindings[j].path);
        }
        free(e->bindings);
    }
    free(o->entries);
    free(o->env_map);
    memset(o, 0, sizeof *o);
}
