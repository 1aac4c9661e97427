/* material.c - the material API: load and parse (strict JSON in json.c, then the schema walk
 * of material_read.c through the key table, then nacre_material_validate), defaults, depths,
 * lighting names and the summary `nacre check` prints. The format is documented in
 * docs/materials.md; the key table in material_schema.c keeps the two in step. */
#define _POSIX_C_SOURCE 200809L

#include "nacre/material.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
#include "json.h"
#include "material_schema.h"
#include "summary_buf.h"
#include "text_file.h"

/* The table's defaults; the units are the one heap default. */
static nacre_material *material_new(void)
{
    nacre_material *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    schema_defaults(SCHEMA_TOP, m);
    if (!(m->units = strdup(schema_find(SCHEMA_TOP, "units")->names[schema_default_unit()]))) {
        free(m);
        return NULL;
    }
    return m;
}

static void layer_defaults(nacre_layer *L)
{
    memset(L, 0, sizeof *L);
    schema_defaults(SCHEMA_LAYER, L);
}

/* "dir/heart.json" -> "heart". */
static char *default_name(const char *file)
{
    const char *b = strrchr(file, '/');
    b = b ? b + 1 : file;
    const char *dot = strrchr(b, '.');
    size_t n = dot && dot != b ? (size_t)(dot - b) : strlen(b);
    return n ? strndup(b, n) : strdup("material");
}

/* ---------------------------------------------------------------- public API */

nacre_result nacre_material_parse(const char *text, size_t len, const char *name,
                                  const char *base_dir, nacre_material **out, nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_parse: out is NULL");
    *out = NULL;
    if (!text && len)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_parse: text is NULL");
    const char *file = name ? name : "<memory>";
    if (len == 0) return NACRE_ERR(err, NACRE_ERROR_PARSE, "%s:1:1: empty file", file);
    if (len > JSON_MAX_BYTES)
        return NACRE_ERR(err, NACRE_ERROR_PARSE,
                         "%s:1:1: file too large: %zu bytes (the limit is 16 MiB)", file, len);

    json_doc d;
    nacre_result r = json_open(&d, text, len, file, err);
    if (r) return r;
    nacre_material *m = material_new();
    if (!m) r = json_oom(&d);
    if (!r) r = material_read(&d, base_dir, m);
    if (!r && !m->name && !(m->name = default_name(file))) r = json_oom(&d);
    json_close(&d);
    if (!r) {
        /* Whatever the file format allows validates; a failure here is a bug in the table. */
        nacre_error why = {0};
        if (nacre_material_validate(m, &why))
            r = NACRE_ERR(err, NACRE_ERROR_PARSE, "%s: the parsed material does not validate: %s", file,
                          why.message);
    }
    if (r) {
        nacre_material_destroy(m);
        return r;
    }
    *out = m;
    return NACRE_OK;
}

static nacre_result parse_text(const char *text, size_t len, const char *name, const char *base_dir, void *out,
                               nacre_error *err)
{
    return nacre_material_parse(text, len, name, base_dir, out, err);
}

nacre_result nacre_material_load(const char *path, nacre_material **out, nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_load: out is NULL");
    *out = NULL;
    if (!path) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_load: path is NULL");
    char *copy;
    nacre_result r = nacre_load_text(path, parse_text, out, &copy, err);
    if (r == NACRE_OK) (*out)->path = copy;
    return r;
}

nacre_material *nacre_material_create_default(int layers)
{
    if (layers < 1 || layers > NACRE_MAX_LAYERS) return NULL;
    nacre_material *m = material_new();
    if (!m) return NULL;
    if (!(m->name = strdup("default"))) {
        nacre_material_destroy(m);
        return NULL;
    }
    m->layer_count = layers;
    for (int i = 0; i < layers; i++) layer_defaults(&m->layers[i]);
    return m;
}

void nacre_material_destroy(nacre_material *m)
{
    if (!m) return;
    for (int i = 0; i < NACRE_MAX_LAYERS; i++) {
        free(m->layers[i].name);
        free(m->layers[i].base_path);
        free(m->layers[i].opacity_path);
        free(m->layers[i].normal_path);
    }
    free(m->path);
    free(m->name);
    free(m->units);
    free(m);
}

bool nacre_material_path_is_gltf(const char *path)
{
    return path && (!strcmp(path, NACRE_GLTF_BASE_COLOR) || !strcmp(path, NACRE_GLTF_NORMAL));
}

bool nacre_material_uses_gltf(const nacre_material *m)
{
    for (int i = 0; m && i < m->layer_count; i++) {
        const nacre_layer *L = &m->layers[i];
        if ((L->base_source == NACRE_SOURCE_MAP && nacre_material_path_is_gltf(L->base_path)) ||
            (L->opacity_source == NACRE_SOURCE_MAP && nacre_material_path_is_gltf(L->opacity_path)) ||
            nacre_material_path_is_gltf(L->normal_path))
            return true;
    }
    return false;
}

void nacre_material_light_radii(const nacre_material *m, int k, double r[3], double R[3])
{
    double R2[3] = {0, 0, 0}, z = 0, last[3] = {0, 0, 0};
    for (int j = 1; j <= k && j < m->layer_count; ++j) {
        double d = m->layers[j].depth_m;
        /* The gap's own extent: d, or under the depth law the part of z_j^2 the gaps above do
         * not cover, so the squares sum to (b z)^2 whatever the slicing. */
        double g = m->blur_law == NACRE_BLUR_LAW_DEPTH ? sqrt(d * (2.0 * z + d)) : d;
        z += d;
        for (int c = 0; c < 3; ++c) {
            /* The two scales multiply in float, as the GPU radii always have. */
            last[c] = (double)(m->blur_per_depth[c] * m->layers[j].blur[c]) * g;
            R2[c] += last[c] * last[c];
        }
    }
    for (int c = 0; c < 3; ++c) {
        if (r) r[c] = last[c];
        if (R) R[c] = sqrt(R2[c]);
    }
}

double nacre_material_total_depth(const nacre_material *m)
{
    double sum = 0;
    if (!m) return 0;
    for (int i = 0; i < m->layer_count; i++) sum += m->layers[i].depth_m;
    return sum;
}

const char *nacre_lighting_name(nacre_lighting l)
{
    const schema_key *k = schema_find(SCHEMA_TOP, "lighting");
    return (unsigned)l < (unsigned)k->name_count ? k->names[l] : "unknown";
}

bool nacre_lighting_from_name(const char *s, nacre_lighting *out)
{
    const schema_key *k = schema_find(SCHEMA_TOP, "lighting");
    for (int i = 0; s && i < k->name_count; i++) {
        if (!strcmp(s, k->names[i])) {
            if (out) *out = (nacre_lighting)i;
            return true;
        }
    }
    return false;
}

/* ---------------------------------------------------------------- summary */

/* Values are shown as the file gives them (colours sRGB-encoded, lengths in its unit), through
 * the key table's conversion. */
static double file_value(schema_group g, const char *key, double stored, double unit)
{
    return schema_to_file(schema_find(g, key), stored, unit);
}

static void sb_colour(nacre_sbuf *b, const char *key, const float c[3])
{
    nacre_sb_printf(b, "[%.3g %.3g %.3g]", file_value(SCHEMA_LAYER, key, c[0], 1), file_value(SCHEMA_LAYER, key, c[1], 1),
              file_value(SCHEMA_LAYER, key, c[2], 1));
}

/* A per-channel scale: one number when the three are one (as the file holds it). */
static void sb_triple(nacre_sbuf *b, const float v[3])
{
    if (v[0] == v[1] && v[1] == v[2]) nacre_sb_printf(b, "%g", v[0]);
    else nacre_sb_printf(b, "[%g %g %g]", v[0], v[1], v[2]);
}

int nacre_material_summary(const nacre_material *m, char *buf, size_t len)
{
    nacre_sbuf b = {buf, len, 0};
    if (buf && len) buf[0] = '\0';
    if (!m) return 0;
    const char *u = m->units ? m->units : "m";
    double unit = m->unit_m > 0 ? m->unit_m : 1.0;

    nacre_sb_printf(&b, "material \"%s\" (format %d), %d layer%s, lighting %s, taps %d, light map %dx%d, "
                  "units %s\n",
              m->name ? m->name : "", m->version, m->layer_count, m->layer_count == 1 ? "" : "s",
              nacre_lighting_name(m->lighting), m->taps, m->lightmap_size, m->lightmap_size, u);
    if (m->specular_strength > 0)
        nacre_sb_printf(&b, "  specular %g (power %g)", m->specular_strength, m->specular_power);
    else
        nacre_sb_printf(&b, "  specular off");
    nacre_sb_printf(&b, ", ambient %g %g %g, shadowing %s, view falloff ", m->ambient[0], m->ambient[1],
              m->ambient[2], m->interlayer_shadowing ? "on" : "off");
    if (m->view_falloff_m > 0)
        nacre_sb_printf(&b, "%g %s", file_value(SCHEMA_TOP, "view_falloff", m->view_falloff_m, unit), u);
    else
        nacre_sb_printf(&b, "total depth");
    nacre_sb_printf(&b, ", blur per depth ");
    sb_triple(&b, m->blur_per_depth);
    if (m->blur_law == NACRE_BLUR_LAW_DEPTH) nacre_sb_printf(&b, " (of the depth, however sliced)");
    if (m->interreflection) nacre_sb_printf(&b, ", interreflection on");
    /* Only when set, so the talk's materials summarize as they always have. */
    if (m->ior > 0) nacre_sb_printf(&b, ", ior %g, fresnel %s", m->ior, m->fresnel ? "on" : "off");
    nacre_sb_printf(&b, "\n");

    int name_w = 0, index_w = m->layer_count > 10 ? 2 : 1;
    for (int i = 0; i < m->layer_count; i++) {
        int w = m->layers[i].name ? (int)strlen(m->layers[i].name) + 2 : 1;
        if (w > name_w) name_w = w;
    }
    const char *tex[3 * NACRE_MAX_LAYERS];
    int ntex = 0;
    double total = 0;
    for (int i = 0; i < m->layer_count; i++) {
        const nacre_layer *L = &m->layers[i];
        char qname[80];
        if (L->name)
            snprintf(qname, sizeof qname, "\"%.60s\"", L->name);
        else
            snprintf(qname, sizeof qname, "-");
        total += L->depth_m;
        nacre_sb_printf(&b, "    %*d %-*s  depth %g %s (total %g %s)  base ", index_w, i, name_w, qname,
                  file_value(SCHEMA_LAYER, "depth", L->depth_m, unit), u,
                  file_value(SCHEMA_LAYER, "depth", total, unit), u);
        if (L->base_source == NACRE_SOURCE_MAP)
            nacre_sb_printf(&b, "%s", L->base_path);
        else
            sb_colour(&b, "base", L->base_color);
        if (L->opacity_source == NACRE_SOURCE_MAP)
            nacre_sb_printf(&b, "  opacity %s x%g", L->opacity_path, L->opacity);
        else if (L->opacity_source == NACRE_SOURCE_BASE_ALPHA)
            nacre_sb_printf(&b, "  opacity base.a x%g", L->opacity);
        else
            nacre_sb_printf(&b, "  opacity %g", L->opacity);
        if (L->normal_path) nacre_sb_printf(&b, "  normal %s x%g", L->normal_path, L->normal_strength);
        if (L->tint[0] != 1 || L->tint[1] != 1 || L->tint[2] != 1) {
            nacre_sb_printf(&b, "  tint ");
            sb_colour(&b, "tint", L->tint);
        }
        nacre_sb_printf(&b, "  blur ");
        sb_triple(&b, L->blur);
        nacre_sb_printf(&b, "\n");

        const char *paths[3] = {L->base_source == NACRE_SOURCE_MAP ? L->base_path : NULL,
                                L->opacity_source == NACRE_SOURCE_MAP ? L->opacity_path : NULL,
                                L->normal_path};
        for (int k = 0; k < 3; k++) {
            if (!paths[k]) continue;
            bool seen = false;
            for (int j = 0; j < ntex && !seen; j++) seen = !strcmp(tex[j], paths[k]);
            if (!seen) tex[ntex++] = paths[k];
        }
    }
    nacre_sb_printf(&b, "  textures: %d\n", ntex);
    return nacre_sb_length(&b);
}

