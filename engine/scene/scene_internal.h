/* scene_internal.h - internal: a scene file in two steps. scene_read.c walks the JSON into a
 * scene_desc (keys, types, ranges; every value's offset kept for later messages);
 * scene_build.c loads what it names (meshes, glTF files, materials, textures) into a nacre_scene,
 * with errors at the entry that caused them. scene_gltf.c holds what comes from a glTF material. */
#ifndef NACRE_SCENE_INTERNAL_H
#define NACRE_SCENE_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>

#include "io.h"
#include "json.h"
#include "nacre/scene.h"

#define SCENE_FORMAT_VERSION 1

typedef struct scene_binding {
    char *name; /* the glTF material's name */
    char *path; /* the material file, as written */
    size_t off; /* the name (key) */
    size_t path_off;
} scene_binding;

typedef struct scene_entry {
    size_t off, mesh_off, material_off, materials_off;
    char *mesh;     /* as written */
    char *material; /* NULL when absent */
    scene_binding *bindings;
    int binding_count;
    double translate[3], rotate[3], scale[3];
    bool has_density;
    double density;
} scene_entry;

typedef struct scene_desc {
    scene_entry *entries;
    int entry_count;
    double density;
    bool has_density; /* the file's texel_density (else the default) */
    bool has_lights, has_camera;
    bool has_tonemap, has_exposure;
    nacre_tonemap tonemap;
    double exposure;
    bool has_background;
    nacre_background background; /* kind and colour; the environment is the scene's */
    size_t background_off;
    char *env_map;               /* "environment"'s map as written; NULL without one */
    size_t env_off;
    double env_intensity, env_rotation;
    int light_count;
    nacre_light lights[NACRE_MAX_LIGHTS];
    nacre_camera camera;
} scene_desc;

/* scene_read.c: the checked document into *out (zeroed first); scene_desc_free also after a failure. */
nacre_result scene_read(json_doc *d, scene_desc *out);
void scene_desc_free(scene_desc *desc);

/* scene_build.c: everything desc names, paths against base_dir, into s (zeroed). */
nacre_result scene_build(json_doc *d, const scene_desc *desc, const char *base_dir, nacre_scene *s);

/* scene.c: a deep copy of m (NULL when out of memory). */
nacre_material *scene_material_clone(const nacre_material *m);
/* scene_build.c: appends a line to s->notes (silently cut when full). */
void scene_note(nacre_scene *s, const char *fmt, ...) NACRE_PRINTF(2, 3);

/* scene_gltf.c: a one-layer material from glTF material gm (NULL: a glTF primitive without a
 * material), its maps named NACRE_GLTF_BASE_COLOR / NACRE_GLTF_NORMAL; NULL when out of memory. */
nacre_material *scene_pbr_material(const nacre_io_gltf_material *gm, const char *name);
/* scene_gltf.c: the textures object o's material takes from gm (its gltf: names) into o->textures,
 * and the one UV0 transform they share applied to mesh (before it is finished). Errors at the
 * entry (offset off): a name gm lacks, a texture on another UV set, transforms that differ, an
 * opacity "base.a" over a glTF image without alpha. `what` names the glTF material in messages. */
nacre_result scene_gltf_textures(json_doc *d, size_t off, const char *what, const nacre_io_gltf_material *gm,
                                 nacre_scene_object *o, nacre_io_mesh *mesh);

/* scene_pick.c: clip-space point (x, y, z, 1) back to world space through inv (column-major). */
bool scene_unproject(const double inv[16], double x, double y, double z, double out[3]);

#endif
