/* The physical scene a material stands for, as JSON for tools/phys/nacre_phys.py
 * (docs/physics.md): nacre's world (metres, +Y up); the script turns it into Blender's. */
#define _DEFAULT_SOURCE /* realpath */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "phys.h"

/* Flat within these: normals' cosine to the first, positions' distance from its plane (m). */
static const double FLAT_COS = 0.99999, FLAT_DIST_M = 1e-7;

static void vec(FILE *f, const char *key, const double *v, int n)
{
    fprintf(f, "\"%s\": [", key);
    for (int i = 0; i < n; ++i) fprintf(f, "%s%.9g", i ? ", " : "", v[i]);
    fputs("]", f);
}

static void vecf(FILE *f, const char *key, const float *v, int n)
{
    double d[4];
    for (int i = 0; i < n; ++i) d[i] = v[i];
    vec(f, key, d, n);
}

/* Paths and names only, so escaping quotes, backslashes and controls is enough. */
void phys_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; ++s) {
        if (*s == '"' || *s == '\\') fprintf(f, "\\%c", *s);
        else if ((unsigned char)*s < 0x20) fprintf(f, "\\u%04x", *s);
        else fputc(*s, f);
    }
    fputc('"', f);
}

static void str(FILE *f, const char *key, const char *s)
{
    fprintf(f, "\"%s\": ", key);
    phys_json_string(f, s);
}

/* A texture's path, absolute: Blender's path handling drops a relative path's leading "../"
 * ("Cannot read 'tests/data/model/../../../materials/...'"). As given when it cannot be resolved
 * (the script then names it). */
static void map_path(FILE *f, const char *key, const char *path)
{
    char abs[PATH_MAX];
    str(f, key, realpath(path, abs) ? abs : path);
}

/* The mesh's one normal when it is flat (a slab's sheets are then exact offsets of it). */
static bool flat_normal(const nacre_mesh *mesh, double n[3])
{
    const nacre_vertex *v = mesh->vertices;
    for (int i = 0; i < 3; ++i) n[i] = v[0].normal[i];
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (uint32_t k = 0; len > 0 && k < mesh->vertex_count; ++k) {
        double c = 0, d = 0;
        for (int i = 0; i < 3; ++i) {
            c += v[k].normal[i] * n[i] / len;
            d += (v[k].position[i] - v[0].position[i]) * n[i] / len;
        }
        if (c < FLAT_COS || fabs(d) > FLAT_DIST_M) len = 0;
    }
    if (!(len > 0)) return false;
    for (int i = 0; i < 3; ++i) n[i] /= len;
    return true;
}

/* A curved mesh's offsets, refused where the sheets down to `depth` would fold (docs/physics.md,
 * section 1): deeper than a fraction of the smallest radius of curvature, or a crease so sharp
 * that its mitre moves the sheet far past the depth. */
static bool curved_offsets(const nacre_mesh *mesh, double depth, phys_offsets *o, nacre_error *err)
{
    if (!phys_offsets_build(mesh, o, err)) return false;
    const char *name = mesh->name ? mesh->name : "?";
    if (depth > 0 && o->max_len > PHYS_MITRE_MAX) {
        const float *p = mesh->vertices[o->max_len_vertex].position;
        phys_fail(err, NACRE_ERROR_UNSUPPORTED, "mesh \"%s\": a crease at (%.4g, %.4g, %.4g) m is too sharp for offset "
                  "sheets: its mitre moves them %.3g times the depth (the limit is %.3g, normals up to 120 degrees "
                  "apart), so they would fold there (docs/physics.md, section 1)", name, p[0], p[1], p[2], o->max_len,
                  PHYS_MITRE_MAX);
        phys_offsets_free(o);
        return false;
    }
    if (depth * o->max_curvature > PHYS_FOLD_FRACTION) {
        const float *p = mesh->vertices[o->max_curvature_vertex].position;
        phys_fail(err, NACRE_ERROR_UNSUPPORTED, "mesh \"%s\": the deepest layer, %.4g mm down, is more than %.2g of the "
                  "mesh's smallest radius of curvature, %.4g mm (near (%.4g, %.4g, %.4g) m): offset sheets shrink by "
                  "1 - depth / radius and fold where it reaches 0, so the physical scene stops at %.4g mm here "
                  "(docs/physics.md, section 1)", name, 1e3 * depth, PHYS_FOLD_FRACTION, 1e3 / o->max_curvature,
                  p[0], p[1], p[2], 1e3 * PHYS_FOLD_FRACTION / o->max_curvature);
        phys_offsets_free(o);
        return false;
    }
    return true;
}

/* The camera nacre draws with, taken apart from its matrix: the image's rows are the view
 * matrix's right and up scaled by the projection, and its w row is the forward direction. */
static void camera(FILE *f, const nacre_mesh *mesh, const nacre_frame_desc *fd, const phys_settings *s)
{
    float vp[16], eye[3];
    nacre_camera_eval(&fd->camera, mesh->bounds_min, mesh->bounds_max, s->width, s->height, vp, eye);
    double fw[3], up[3], fl = 0, ul = 0, dist = 0;
    for (int i = 0; i < 3; ++i) {
        fw[i] = vp[i * 4 + 3];
        up[i] = -vp[i * 4 + 1];
        fl += fw[i] * fw[i];
        ul += up[i] * up[i];
        double c = 0.5 * (mesh->bounds_min[i] + mesh->bounds_max[i]) - eye[i];
        dist += c * c;
    }
    fl = sqrt(fl), ul = sqrt(ul), dist = sqrt(dist);
    for (int i = 0; i < 3; ++i) fw[i] /= fl, up[i] /= ul;
    double e[3] = {eye[0], eye[1], eye[2]};
    fputs("  \"camera\": {", f);
    vec(f, "eye", e, 3), fputs(", ", f);
    vec(f, "forward", fw, 3), fputs(", ", f);
    vec(f, "up", up, 3);
    /* |row 1| is 1 / tan(fov / 2). The clip planes only need to hold the mesh. */
    fprintf(f, ", \"fov_deg\": %.9g, \"near\": %.9g, \"far\": %.9g},\n", 2.0 * atan(1.0 / ul) * 180.0 / 3.14159265358979323846,
            fmax(1e-2 * dist, 1e-6), 1e2 * dist + 1.0);
}

static void lights(FILE *f, const nacre_frame_desc *fd)
{
    fputs("  \"lights\": [", f);
    for (int i = 0; i < fd->light_count; ++i) {
        const nacre_light *l = &fd->lights[i];
        /* nacre's defaults: colour 0 is white, intensity 0 is 1 (nacre.h). */
        bool black = l->color[0] == 0 && l->color[1] == 0 && l->color[2] == 0;
        double in = l->intensity != 0 ? l->intensity : 1, c[3], d[3], dl = 0;
        for (int k = 0; k < 3; ++k) c[k] = (black ? 1.0 : l->color[k]) * in, dl += l->direction[k] * l->direction[k];
        dl = sqrt(dl);
        for (int k = 0; k < 3; ++k) d[k] = dl > 0 ? l->direction[k] / dl : (k == 1);
        fprintf(f, "%s{\"type\": \"sun\", ", i ? ", " : "");
        vec(f, "direction", d, 3), fputs(", ", f);
        vec(f, "color", c, 3), fputs("}", f);
    }
    fputs("],\n", f);
}

/* n: a flat mesh's normal; else o, a curved mesh's offsets (and its own normals, which the
 * offset sheets keep: parallel surfaces share them). */
static void mesh_data(FILE *f, const nacre_mesh *mesh, const double n[3], const phys_offsets *o)
{
    fputs("  \"mesh\": {", f);
    if (o) {
        fprintf(f, "\"normal\": null, \"closed\": %s,\n    \"offsets\": [", o->closed ? "true" : "false");
        for (uint32_t k = 0; k < mesh->vertex_count; ++k)
            fprintf(f, "%s%.9g, %.9g, %.9g", k ? ", " : "", o->dir[k][0], o->dir[k][1], o->dir[k][2]);
        fputs("],\n    \"normals\": [", f);
        for (uint32_t k = 0; k < mesh->vertex_count; ++k) {
            const float *v = mesh->vertices[k].normal;
            fprintf(f, "%s%.9g, %.9g, %.9g", k ? ", " : "", v[0], v[1], v[2]);
        }
        fputs("],\n    \"boundary\": [", f);
        for (uint32_t k = 0; k < 2 * o->boundary_count; ++k) fprintf(f, "%s%u", k ? ", " : "", o->boundary[k]);
        fputs("]", f);
    } else {
        vec(f, "normal", n, 3);
    }
    fputs(",\n    \"positions\": [", f);
    for (uint32_t k = 0; k < mesh->vertex_count; ++k) {
        const float *p = mesh->vertices[k].position;
        fprintf(f, "%s%.9g, %.9g, %.9g", k ? ", " : "", p[0], p[1], p[2]);
    }
    fputs("],\n    \"uvs\": [", f);
    for (uint32_t k = 0; k < mesh->vertex_count; ++k) {
        const float *t = mesh->vertices[k].uv;
        fprintf(f, "%s%.9g, %.9g", k ? ", " : "", t[0], t[1]);
    }
    fputs("],\n    \"indices\": [", f);
    for (uint32_t k = 0; k < mesh->index_count; ++k) fprintf(f, "%s%u", k ? ", " : "", mesh->indices[k]);
    fputs("]},\n", f);
}

/* in_medium: the gap below the sheet is --medium's, whose absorption stands in for the tint
 * (docs/physics.md, section 1): the sheet's transparent part is clear, so the gap's absorption is
 * counted once. */
static void layer(FILE *f, const nacre_layer *l, double z, bool last, bool in_medium)
{
    fprintf(f, "    {\"z_m\": %.9g, ", z);
    if (l->base_source == NACRE_SOURCE_MAP) map_path(f, "base_map", l->base_path);
    else vecf(f, "base", l->base_color, 3);
    static const char *const src[] = {"constant", "map", "base_alpha"};
    fprintf(f, ", \"opacity_source\": \"%s\", \"opacity\": %.9g, ", src[l->opacity_source], l->opacity);
    if (l->opacity_source == NACRE_SOURCE_MAP) map_path(f, "opacity_map", l->opacity_path), fputs(", ", f);
    if (l->normal_path) map_path(f, "normal_map", l->normal_path), fputs(", ", f);
    fprintf(f, "\"normal_strength\": %.9g, ", l->normal_strength);
    static const float clear[3] = {1, 1, 1};
    vecf(f, "tint", in_medium ? clear : l->tint, 3);
    fprintf(f, "}%s\n", last ? "" : ",");
}

/* With an ior: the smooth refractive boundary just above sheet 0 (docs/physics.md), bent by
 * layer 0's normal map as nacre refracts the view through it; null without. */
static void interface(FILE *f, const nacre_material *m, double depth)
{
    if (!(m->ior > 0)) {
        fputs("  \"interface\": null,\n", f);
        return;
    }
    /* Far enough above sheet 0 to be a separate surface to Cycles, near enough that its parallax
     * (height x tan) stays far below a texel of any material here. */
    double h = depth > 0 ? fmin(1e-3 * depth, 1e-5) : 1e-5;
    const nacre_layer *l = &m->layers[0];
    fprintf(f, "  \"interface\": {\"ior\": %.9g, \"z_m\": %.9g, ", m->ior, -h);
    if (l->normal_path) map_path(f, "normal_map", l->normal_path), fputs(", ", f);
    fprintf(f, "\"normal_strength\": %.9g},\n", l->normal_strength);
}

/* The media top down, each between two depths (m): the last reaches the deepest sheet at z. A
 * medium that absorbs and scatters nothing is left out. Per mm on the command line, per metre in
 * Cycles. false (err set) when the thicknesses reach the deepest sheet. */
static bool media(FILE *f, const phys_medium *pm, double z, nacre_error *err)
{
    double top = 0, given = 0;
    for (int i = 0; i + 1 < pm->count; ++i) given += 1e-3 * pm->slab[i].thickness_mm;
    /* Depths are floats in the material: equal to a part in a million is equal. */
    if (pm->count > 1 && !(given < z * (1 - 1e-6))) {
        return phys_fail(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "--medium: the media above the last are %.6g mm thick, but the deepest sheet is %.6g mm "
                         "down: the last medium would have no room",
                         1e3 * given, 1e3 * z);
    }
    fputs("  \"media\": [", f);
    bool first = true;
    for (int i = 0; i < pm->count; ++i) {
        const phys_slab *l = &pm->slab[i];
        double bottom = i + 1 < pm->count ? top + 1e-3 * l->thickness_mm : z;
        double sca[3], ab[3];
        bool on = false;
        for (int c = 0; c < 3; ++c) sca[c] = 1e3 * l->scatter[c], ab[c] = 1e3 * l->absorb[c], on |= sca[c] > 0 || ab[c] > 0;
        if (on) {
            fprintf(f, "%s\n    {\"z_top_m\": %.9g, \"z_bottom_m\": %.9g, ", first ? "" : ",", top, bottom);
            vec(f, "scatter_per_m", sca, 3);
            fputs(", ", f);
            vec(f, "absorb_per_m", ab, 3);
            fprintf(f, ", \"g\": %.9g}", (double)l->g);
            first = false;
        }
        top = bottom;
    }
    fputs("],\n", f);
    return true;
}

/* The material's own gap media (sigma_a, sigma_s and g, per metre stored): a solid of that
 * medium in each gap that has one, between the sheets above and below it. */
static bool gap_absorbs(const nacre_material *m, int k)
{
    const nacre_layer *l = &m->layers[k];
    return k > 0 && l->depth_m > 0 &&
           (l->sigma_a[0] > 0 || l->sigma_a[1] > 0 || l->sigma_a[2] > 0 || l->sigma_s[0] > 0 || l->sigma_s[1] > 0 ||
            l->sigma_s[2] > 0);
}

static void gap_media(FILE *f, const nacre_material *m)
{
    fputs("  \"media\": [", f);
    double z = 0;
    bool first = true;
    for (int k = 0; k < m->layer_count; ++k) {
        double top = z;
        z += m->layers[k].depth_m;
        if (!gap_absorbs(m, k)) continue;
        fprintf(f, "%s\n    {\"z_top_m\": %.9g, \"z_bottom_m\": %.9g, ", first ? "" : ",", top, z);
        const nacre_layer *l = &m->layers[k];
        /* Written as before for an absorbing gap, so its scene (and cache key) stays the same. */
        if (l->sigma_s[0] > 0 || l->sigma_s[1] > 0 || l->sigma_s[2] > 0) vecf(f, "scatter_per_m", l->sigma_s, 3);
        else fputs("\"scatter_per_m\": [0, 0, 0]", f);
        fputs(", ", f);
        vecf(f, "absorb_per_m", l->sigma_a, 3);
        if (l->sigma_s[0] > 0 || l->sigma_s[1] > 0 || l->sigma_s[2] > 0) fprintf(f, ", \"g\": %.9g}", (double)l->scatter_g);
        else fputs(", \"g\": 0}", f);
        first = false;
    }
    fputs("],\n", f);
}

/* The ground truth needs what it is the truth of: a medium (the gaps' own or --medium) and the
 * dielectric boundary of the material's ior. */
static bool truth_ok(const nacre_material *m, bool medium, nacre_error *err)
{
    const char *name = m->name ? m->name : "?";
    if (!(m->ior > 0))
        return phys_fail(err, NACRE_ERROR_INVALID_ARGUMENT, "material \"%s\": --truth puts the layers under a dielectric "
                         "boundary of the material's \"ior\", and it has none", name);
    if (!medium)
        return phys_fail(err, NACRE_ERROR_INVALID_ARGUMENT, "material \"%s\": --truth needs a medium: the gaps' sigma_a, "
                         "sigma_s and g, or --medium", name);
    return true;
}

char *phys_scene_json(const nacre_material *m, const nacre_mesh *mesh, const nacre_frame_desc *fd,
                      const phys_settings *s, nacre_error *err)
{
    if (nacre_material_uses_gltf(m)) {
        phys_fail(err, NACRE_ERROR_UNSUPPORTED, "material \"%s\" takes maps from a glTF material (gltf:...): not in "
                  "a physical scene yet", m->name ? m->name : "?");
        return NULL;
    }
    double n[3], depth = 0;
    bool absorbs = false;
    for (int k = 0; k < m->layer_count; ++k) depth += m->layers[k].depth_m, absorbs |= gap_absorbs(m, k);
    /* Two media in one gap would count its absorption twice (issue 23). */
    if (absorbs && phys_medium_on(&s->medium)) {
        phys_fail(err, NACRE_ERROR_INVALID_ARGUMENT, "material \"%s\" gives its gaps a medium (sigma_a, sigma_s) and --medium "
                  "fills them too: use one of the two", m->name ? m->name : "?");
        return NULL;
    }
    if (s->truth && !truth_ok(m, absorbs || phys_medium_on(&s->medium), err)) return NULL;
    phys_offsets off, *curved = NULL;
    if (!flat_normal(mesh, n)) {
        if (!curved_offsets(mesh, depth, &off, err)) return NULL;
        curved = &off;
    }
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) {
        if (curved) phys_offsets_free(curved);
        phys_fail(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
        return NULL;
    }
    fprintf(f, "{\n  \"format\": 1, \"width\": %d, \"height\": %d, \"pixel_filter\": \"%s\",\n", s->width, s->height,
            phys_filter_name(s->filter));
    camera(f, mesh, fd, s);
    lights(f, fd);
    fputs("  ", f);
    vecf(f, "ambient", m->ambient, 3);
    if (s->env_path) {
        /* nacre's environment at intensity X lights as a world of strength pi X (its lights are
         * suns of pi I: docs/physics.md, units). */
        fputs(",\n  \"environment\": {", f);
        str(f, "map", s->env_path);
        fprintf(f, ", \"strength\": %.9g, \"rotation\": %.9g, \"background\": %s}", 3.14159265358979323846 * s->env_intensity,
                s->env_rotation, s->env_background ? "true" : "false");
    }
    fprintf(f, ",\n  \"specular\": {\"strength\": %.9g, \"power\": %.9g},\n", m->specular_strength, m->specular_power);
    mesh_data(f, mesh, n, curved);
    if (s->ground) phys_ground_json(f, mesh);
    if (curved) phys_offsets_free(curved);
    bool medium = m->layer_count > 1 && depth > 0 && phys_medium_on(&s->medium);
    fputs("  \"layers\": [\n", f);
    double z = 0;
    for (int k = 0; k < m->layer_count; ++k) {
        z += m->layers[k].depth_m;
        /* The media reach from sheet 0 to the deepest: every gap below a sheet but the last. */
        layer(f, &m->layers[k], z, k == m->layer_count - 1, medium && k < m->layer_count - 1);
    }
    fputs("  ],\n", f);
    interface(f, m, z);
    if (medium && !media(f, &s->medium, z, err)) {
        fclose(f);
        free(text);
        return NULL;
    }
    if (!medium) gap_media(f, m);
    medium |= absorbs;
    /* Cycles' defaults cut light paths short (docs/physics.md, pitfalls): each sheet is crossed
     * twice per round trip and interreflections cross more; a medium scatters hundreds of times. */
    if (s->truth) {
        /* Every kind alike: Cycles' total cap (max) would stop volume paths at 64 otherwise. */
        fprintf(f, "  \"truth\": true,\n  \"bounces\": {\"max\": %d, \"volume\": %d, \"transparent\": %d},\n",
                PHYS_TRUTH_BOUNCES, PHYS_TRUTH_BOUNCES, PHYS_TRUTH_BOUNCES);
    } else {
        fprintf(f, "  \"bounces\": {\"max\": 64, \"volume\": %d, \"transparent\": %d},\n", medium ? 512 : 0,
                4 * m->layer_count + 8);
    }
    fprintf(f, "  \"convergence\": {\"start_samples\": %d, \"max_samples\": %d, \"tolerance\": %.9g}\n}\n",
            s->start_samples, s->max_samples, s->tolerance);
    if (fclose(f) != 0) {
        free(text);
        phys_fail(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
        return NULL;
    }
    return text;
}
