/* nacre phys --ground (docs/physics.md, "Ground"): a plain diffuse floor under the object, in
 * Cycles' scene (phys_ground_json) and in the nacre scene file of the same physical scene
 * (phys_nacre_scene_write), so that both renderers show the object's cast shadow. */
#define _DEFAULT_SOURCE /* realpath */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/util.h"
#include "phys.h"

/* The built-in plane's side (engine/mesh/mesh.c): it lies in XY facing +Z. */
static const double BUILTIN_PLANE_M = 0.2;

void phys_ground_of(const nacre_mesh *mesh, phys_ground *g)
{
    double r = 0;
    for (int i = 0; i < 3; ++i) {
        double h = 0.5 * (mesh->bounds_max[i] - mesh->bounds_min[i]);
        r += h * h;
        g->centre[i] = 0.5 * (mesh->bounds_min[i] + mesh->bounds_max[i]);
    }
    r = sqrt(r);
    g->centre[1] = mesh->bounds_min[1] - PHYS_GROUND_GAP * r;
    g->side = PHYS_GROUND_SIDE * r;
    g->albedo = PHYS_GROUND_ALBEDO;
}

void phys_ground_json(FILE *f, const nacre_mesh *mesh)
{
    phys_ground g;
    phys_ground_of(mesh, &g);
    fprintf(f, "  \"ground\": {\"centre\": [%.9g, %.9g, %.9g], \"side_m\": %.9g, \"albedo\": %.9g},\n", g.centre[0],
            g.centre[1], g.centre[2], g.side, g.albedo);
}

static bool commit(nacre_atomic_file *a, nacre_error *err)
{
    char msg[512];
    if (!nacre_atomic_commit(a, msg, sizeof msg)) return phys_fail(err, NACRE_ERROR_IO, "%s", msg);
    return true;
}

/* The ground's material: one opaque layer of the albedo, no specular, under the object's
 * ambient (the uniform sky Cycles' world holds: docs/physics.md, units). One opaque layer
 * renders as a Lambertian of albedo = base (docs/physics.md, section 4); a material file's base
 * is sRGB-encoded, so the linear albedo is written encoded. */
static bool ground_material(const char *path, const nacre_material *m, double albedo, nacre_error *err)
{
    char msg[512];
    nacre_atomic_file a;
    if (!nacre_atomic_open(&a, path, msg, sizeof msg)) return phys_fail(err, NACRE_ERROR_IO, "%s", msg);
    fprintf(a.f, "{ \"nacre\": 1, \"name\": \"ground\", \"ambient\": [%.9g, %.9g, %.9g],\n", m->ambient[0], m->ambient[1],
            m->ambient[2]);
    double b = nacre_srgb_encode(albedo);
    fprintf(a.f, "  \"layers\": [ { \"base\": [%.9g, %.9g, %.9g] } ] }\n", b, b, b);
    return commit(&a, err);
}

bool phys_nacre_scene_write(const char *path, const char *material_path, const char *mesh_name,
                            const nacre_material *m, const nacre_mesh *mesh, const nacre_frame_desc *fd,
                            const phys_settings *s, nacre_error *err)
{
    char mat_abs[PATH_MAX], mesh_abs[PATH_MAX], ground_path[PATH_MAX + 16], msg[512];
    if (!realpath(material_path, mat_abs))
        return phys_fail(err, NACRE_ERROR_IO, "--scene-out: cannot resolve the material's path %s", material_path);
    const char *mesh_ref = mesh_name;
    if (!nacre_mesh_is_builtin(mesh_name)) {
        if (!realpath(mesh_name, mesh_abs))
            return phys_fail(err, NACRE_ERROR_IO, "--scene-out: cannot resolve the mesh's path %s", mesh_name);
        mesh_ref = mesh_abs;
    }
    /* The ground's material beside the scene: PATH without ".json", then "-ground.json". */
    size_t n = strlen(path);
    if (n >= 5 && !strcmp(path + n - 5, ".json")) n -= 5;
    if (n >= PATH_MAX) return phys_fail(err, NACRE_ERROR_INVALID_ARGUMENT, "--scene-out: path too long");
    snprintf(ground_path, sizeof ground_path, "%.*s-ground.json", (int)n, path);
    phys_ground g;
    phys_ground_of(mesh, &g);
    if (s->ground && !ground_material(ground_path, m, g.albedo, err)) return false;
    nacre_atomic_file a;
    if (!nacre_atomic_open(&a, path, msg, sizeof msg)) return phys_fail(err, NACRE_ERROR_IO, "%s", msg);
    FILE *f = a.f;
    fputs("{\n  \"nacre_scene\": 1,\n  \"objects\": [\n    { \"mesh\": ", f);
    phys_json_string(f, mesh_ref);
    fputs(", \"material\": ", f);
    phys_json_string(f, mat_abs);
    fputs(" }", f);
    if (s->ground) {
        /* The built-in plane turned to face +Y and scaled to the ground's side. */
        /* Beside the scene: its name alone, as the scene's paths are relative to it. */
        const char *slash = strrchr(ground_path, '/');
        fputs(",\n    { \"mesh\": \"plane\", \"material\": ", f);
        phys_json_string(f, slash ? slash + 1 : ground_path);
        fprintf(f, ", \"rotate\": [-90, 0, 0], \"translate\": [%.9g, %.9g, %.9g], \"scale\": %.9g }", g.centre[0],
                g.centre[1], g.centre[2], g.side / BUILTIN_PLANE_M);
    }
    fputs("\n  ],\n  \"lights\": [", f);
    for (int i = 0; i < fd->light_count; ++i) {
        const nacre_light *l = &fd->lights[i];
        /* nacre's defaults: colour 0 is white, intensity 0 is 1 (nacre.h). */
        bool black = l->color[0] == 0 && l->color[1] == 0 && l->color[2] == 0;
        fprintf(f, "%s\n    { \"type\": \"directional\", \"direction\": [%.9g, %.9g, %.9g], \"color\": [%.9g, %.9g, %.9g], "
                "\"intensity\": %.9g }", i ? "," : "", l->direction[0], l->direction[1], l->direction[2],
                black ? 1.0 : l->color[0], black ? 1.0 : l->color[1], black ? 1.0 : l->color[2],
                l->intensity != 0 ? l->intensity : 1.0);
    }
    /* Placed where phys's camera is (the mesh's orbit, not the scene's bounds, which the ground
     * widens), looking at the same centre. */
    float vp[16], eye[3];
    nacre_camera_eval(&fd->camera, mesh->bounds_min, mesh->bounds_max, s->width, s->height, vp, eye);
    double at[3];
    for (int i = 0; i < 3; ++i)
        at[i] = fd->camera.placed ? fd->camera.at[i] : 0.5 * (mesh->bounds_min[i] + mesh->bounds_max[i]) + fd->camera.target[i];
    fprintf(f, "\n  ],\n  \"camera\": { \"eye\": [%.9g, %.9g, %.9g], \"at\": [%.9g, %.9g, %.9g], \"fov\": %.9g }", eye[0],
            eye[1], eye[2], at[0], at[1], at[2], fd->camera.fov_deg > 0 ? fd->camera.fov_deg : 35.0);
    if (s->env_path) {
        fputs(",\n  \"environment\": { \"map\": ", f);
        phys_json_string(f, s->env_path);
        fprintf(f, ", \"intensity\": %.9g, \"rotation\": %.9g }", s->env_intensity, s->env_rotation);
    }
    fputs("\n}\n", f);
    return commit(&a, err);
}
