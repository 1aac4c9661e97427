/* scene.c - the scene API (nacre/scene.h): load and parse (strict JSON in json.c, the walk of
 * scene_read.c, the loading of scene_build.c), a scene of one object, copies, destroy, and the
 * cheap test that tells a scene file from a material file. The format is docs/scenes.md. */
#define _POSIX_C_SOURCE 200809L

#include "nacre/scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "scene_internal.h"
#include "text_file.h"

static char *dup_or_null(const char *s, bool *ok)
{
    if (!s) return NULL;
    char *d = strdup(s);
    if (!d) *ok = false;
    return d;
}

nacre_material *scene_material_clone(const nacre_material *m)
{
    nacre_material *c = malloc(sizeof *c);
    if (!c) return NULL;
    memcpy(c, m, sizeof *c);
    bool ok = true;
    c->path = dup_or_null(m->path, &ok);
    c->name = dup_or_null(m->name, &ok);
    c->units = dup_or_null(m->units, &ok);
#define DUP_SURFACE(f) c->f = dup_or_null(m->f, &ok);
    NACRE_SURFACE_MAPS(DUP_SURFACE)
#undef DUP_SURFACE
    for (int i = 0; i < NACRE_MAX_LAYERS; i++) {
        nacre_layer *L = &c->layers[i];
        const nacre_layer *S = &m->layers[i];
        L->name = dup_or_null(S->name, &ok);
        L->base_path = dup_or_null(S->base_path, &ok);
        L->opacity_path = dup_or_null(S->opacity_path, &ok);
        L->normal_path = dup_or_null(S->normal_path, &ok);
    }
    if (!ok) {
        nacre_material_destroy(c);
        return NULL;
    }
    return c;
}

static nacre_mesh *mesh_clone(const nacre_mesh *m)
{
    nacre_mesh *c = malloc(sizeof *c);
    if (!c) return NULL;
    memcpy(c, m, sizeof *c);
    bool ok = true;
    c->name = dup_or_null(m->name, &ok);
    c->vertices = malloc((size_t)m->vertex_count * sizeof *c->vertices);
    const size_t ni = m->lm_index_count > m->index_count ? m->lm_index_count : m->index_count; /* skirts too */
    c->indices = malloc(ni * sizeof *c->indices);
    if (!ok || !c->vertices || !c->indices) {
        nacre_mesh_destroy(c);
        return NULL;
    }
    memcpy(c->vertices, m->vertices, (size_t)m->vertex_count * sizeof *c->vertices);
    memcpy(c->indices, m->indices, ni * sizeof *c->indices);
    return c;
}

void nacre_scene_destroy(nacre_scene *s)
{
    if (!s) return;
    nacre_env_specular_free(&s->env_specular);
    free(s->env_map);
    for (uint32_t i = 0; s->objects && i < s->object_count; i++) {
        nacre_scene_object *o = &s->objects[i];
        free(o->name);
        free(o->gltf_material);
        free(o->mesh_path);
        nacre_mesh_destroy(o->mesh);
        nacre_material_destroy(o->material);
        for (uint32_t t = 0; o->textures && t < o->texture_count; t++) {
            free(o->textures[t].name);
            free(o->textures[t].path);
            free(o->textures[t].data);
        }
        free(o->textures);
    }
    free(s->objects);
    free(s->path);
    free(s);
}

nacre_result nacre_scene_parse(const char *text, size_t len, const char *name, const char *base_dir,
                               nacre_scene **out, nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_scene_parse: out is NULL");
    *out = NULL;
    if (!text && len) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_scene_parse: text is NULL");
    const char *file = name ? name : "<memory>";
    if (len == 0) return NACRE_ERR(err, NACRE_ERROR_PARSE, "%s:1:1: empty file", file);
    if (len > JSON_MAX_BYTES)
        return NACRE_ERR(err, NACRE_ERROR_PARSE, "%s:1:1: file too large: %zu bytes (the limit is 16 MiB)", file, len);
    json_doc d;
    nacre_result r = json_open(&d, text, len, file, err);
    if (r) return r;
    scene_desc desc;
    nacre_scene *s = calloc(1, sizeof *s);
    r = s ? scene_read(&d, &desc) : json_oom(&d);
    if (!r) r = scene_build(&d, &desc, base_dir, s);
    if (s) scene_desc_free(&desc);
    json_close(&d);
    if (r) {
        nacre_scene_destroy(s);
        return r;
    }
    *out = s;
    return NACRE_OK;
}

static nacre_result parse_text(const char *text, size_t len, const char *name, const char *base_dir, void *out,
                               nacre_error *err)
{
    return nacre_scene_parse(text, len, name, base_dir, out, err);
}

nacre_result nacre_scene_load(const char *path, nacre_scene **out, nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_scene_load: out is NULL");
    *out = NULL;
    if (!path) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_scene_load: path is NULL");
    char *copy;
    nacre_result r = nacre_load_text(path, parse_text, out, &copy, err);
    if (r == NACRE_OK) (*out)->path = copy;
    return r;
}

nacre_result nacre_scene_from_object(const nacre_material *material, const nacre_mesh *mesh, nacre_scene **out,
                                     nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_scene_from_object: out is NULL");
    *out = NULL;
    if (!material || !mesh)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_scene_from_object: the material or mesh is NULL");
    nacre_scene *s = calloc(1, sizeof *s);
    nacre_scene_object *o = calloc(1, sizeof *o);
    if (s && o) {
        s->objects = o;
        s->object_count = 1;
        o->name = strdup(mesh->name ? mesh->name : "mesh");
        o->mesh = mesh_clone(mesh);
        o->material = scene_material_clone(material);
    }
    if (!s || !o || !o->name || !o->mesh || !o->material) {
        if (s) nacre_scene_destroy(s);
        else free(o);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "nacre_scene_from_object: out of memory");
    }
    memcpy(s->bounds_min, mesh->bounds_min, sizeof s->bounds_min);
    memcpy(s->bounds_max, mesh->bounds_max, sizeof s->bounds_max);
    *out = s;
    return NACRE_OK;
}

/* Whether the top-level object of text has the key "nacre_scene" among the members it shows. */
static bool has_scene_key(const char *t, size_t n)
{
    size_t i = 0;
    while (i < n && (t[i] == ' ' || t[i] == '\t' || t[i] == '\n' || t[i] == '\r')) i++;
    if (i >= n || t[i] != '{') return false;
    int depth = 0;
    bool expect_key = false;
    for (; i < n; i++) {
        char c = t[i];
        if (c == '{' || c == '[') depth++, expect_key = c == '{' && depth == 1;
        else if (c == '}' || c == ']') depth--;
        else if (c == ',') expect_key = depth == 1;
        else if (c == '"') {
            size_t start = ++i;
            while (i < n && t[i] != '"') i += t[i] == '\\' ? 2 : 1;
            if (i >= n) return false;
            if (expect_key && i - start == 11 && !memcmp(t + start, "nacre_scene", 11)) return true;
            expect_key = false;
        }
        if (depth <= 0) return false;
    }
    return false;
}

/* The parsed document's top-level keys, when it parses. */
static bool parsed_has_scene_key(const char *text, size_t len, bool *parsed)
{
    json_doc d;
    nacre_error quiet = {0};
    *parsed = json_open(&d, text, len, "", &quiet) == NACRE_OK;
    bool found = false;
    if (*parsed && json_kind_of(&d, 0) == JSON_OBJECT) {
        json_members k;
        json_members_begin(&k, &d, 0);
        for (int key, val; !found && json_members_next(&k, &d, &key, &val);) {
            char *name = json_decode(&d, key);
            found = name && !strcmp(name, "nacre_scene");
            free(name);
        }
    }
    json_close(&d);
    return found;
}

bool nacre_scene_file_is_scene(const char *path)
{
    if (!path) return false;
    /* The whole file: a long comment or a long "objects" array can come first. */
    char *buf = NULL;
    size_t len = 0;
    nacre_error quiet = {0};
    if (nacre_read_text(path, &buf, &len, &quiet) != NACRE_OK) return false;
    if (!len) {
        free(buf); /* an empty file is read as a one-byte buffer */
        return false;
    }
    bool parsed, scene = parsed_has_scene_key(buf, len, &parsed);
    if (!parsed) {
        /* A broken scene still goes to the scene parser, for its located message. */
        json_blank_comments(buf, len);
        scene = has_scene_key(buf, len);
    }
    free(buf);
    return scene;
}
