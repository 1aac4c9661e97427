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
#include "nacre/optics.h"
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
#define FREE_SURFACE(f) free(m->f);
    NACRE_SURFACE_MAPS(FREE_SURFACE)
#undef FREE_SURFACE
    free(m->path);
    free(m->name);
    free(m->units);
    free(m);
}

/* strdup of NULL is NULL; false only when memory ran out. */
static bool dup_str(char **dst, const char *src)
{
    *dst = src ? strdup(src) : NULL;
    return !src || *dst;
}

nacre_result nacre_material_clone(const nacre_material *m, nacre_material **out, nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_clone: out is NULL");
    *out = NULL;
    if (!m) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_clone: material is NULL");
    nacre_material *c = malloc(sizeof *c);
    if (!c) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "nacre_material_clone: out of memory");
    *c = *m; /* every number; the strings, the only members that own memory, follow */
    c->path = c->name = c->units = NULL;
#define NULL_SURFACE(f) c->f = NULL;
    NACRE_SURFACE_MAPS(NULL_SURFACE)
#undef NULL_SURFACE
    for (int i = 0; i < NACRE_MAX_LAYERS; i++) {
        nacre_layer *l = &c->layers[i];
        l->name = l->base_path = l->opacity_path = l->normal_path = NULL;
    }
    bool ok = dup_str(&c->path, m->path) && dup_str(&c->name, m->name) && dup_str(&c->units, m->units);
#define DUP_SURFACE(f) ok = ok && dup_str(&c->f, m->f);
    NACRE_SURFACE_MAPS(DUP_SURFACE)
#undef DUP_SURFACE
    for (int i = 0; i < NACRE_MAX_LAYERS && ok; i++) {
        const nacre_layer *s = &m->layers[i];
        nacre_layer *l = &c->layers[i];
        ok = dup_str(&l->name, s->name) && dup_str(&l->base_path, s->base_path) &&
             dup_str(&l->opacity_path, s->opacity_path) && dup_str(&l->normal_path, s->normal_path);
    }
    if (!ok) {
        nacre_material_destroy(c);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "nacre_material_clone: out of memory");
    }
    *out = c;
    return NACRE_OK;
}

bool nacre_material_uses_gltf(const nacre_material *m)
{
#define SURFACE_GLTF(f) if (m && nacre_material_path_is_gltf(m->f)) return true;
    NACRE_SURFACE_MAPS(SURFACE_GLTF)
#undef SURFACE_GLTF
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
        nacre_gap_optics o = {0};
        if (m->layers[j].sigma_s[0] > 0 || m->layers[j].sigma_s[1] > 0 || m->layers[j].sigma_s[2] > 0)
            nacre_material_gap_optics(m, j, &o);
        for (int c = 0; c < 3; ++c) {
            /* The two scales multiply in float, as the GPU radii always have; a scattering
             * gap's radius is its medium's (nacre/optics.h). */
            last[c] = o.derived ? o.light_radius_m[c] : (double)(m->blur_per_depth[c] * m->layers[j].blur[c]) * g;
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

bool nacre_material_uses_lightmaps(const nacre_material *m)
{
    return m && m->lighting == NACRE_LIGHTING_LIGHTMAP && m->layer_count > 1;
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

/* A per-channel value: one number when the three are one (as the file holds it). */
static void sb_triple(nacre_sbuf *b, const schema_key *k, const float v[3], double unit)
{
    double f[3];
    for (int c = 0; c < 3; c++) f[c] = schema_to_file(k, v[c], unit);
    if (k->type != SCHEMA_RGB && k->type != SCHEMA_COLOUR_MAP && f[0] == f[1] && f[1] == f[2]) nacre_sb_printf(b, "%g", f[0]);
    else if (k->unit == SCHEMA_SRGB) nacre_sb_printf(b, "[%.3g %.3g %.3g]", f[0], f[1], f[2]);
    else nacre_sb_printf(b, "[%g %g %g]", f[0], f[1], f[2]);
}

/* Whether a layer key holds something other than its default (a map key: a map). */
static bool layer_key_set(const schema_key *k, const nacre_layer *L, double unit)
{
    const void *f = schema_field_c(k, L);
    switch (k->type) {
    case SCHEMA_TEXTURE:
    case SCHEMA_STRING: return *(char *const *)f != NULL;
    case SCHEMA_NUMBER: return *(const float *)f != schema_to_stored(k, k->def[0], unit);
    case SCHEMA_RGB:
    case SCHEMA_GREY_RGB:
        for (int c = 0; c < 3; c++)
            if (((const float *)f)[c] != schema_to_stored(k, k->def[c], unit)) return true;
        return false;
    default: return true;
    }
}

/* One layer key's value as its row's summary shows it; `total` is the sum of a length down to
 * this layer. */
static void sb_layer_value(nacre_sbuf *b, const schema_key *k, const nacre_layer *L, double unit, const char *u,
                           double total)
{
    const void *f = schema_field_c(k, L);
    switch (k->type) {
    case SCHEMA_COLOUR_MAP:
        if (L->base_source == NACRE_SOURCE_MAP) nacre_sb_printf(b, "%s", L->base_path);
        else sb_triple(b, k, f, unit);
        break;
    case SCHEMA_OPACITY:
        if (L->opacity_source == NACRE_SOURCE_MAP) nacre_sb_printf(b, "%s x%g", L->opacity_path, L->opacity);
        else if (L->opacity_source == NACRE_SOURCE_BASE_ALPHA) nacre_sb_printf(b, "base.a x%g", L->opacity);
        else nacre_sb_printf(b, "%g", L->opacity);
        break;
    case SCHEMA_TEXTURE:
    case SCHEMA_STRING: nacre_sb_printf(b, "%s", *(char *const *)f); break;
    case SCHEMA_RGB:
    case SCHEMA_GREY_RGB: sb_triple(b, k, f, unit); break;
    default: nacre_sb_printf(b, "%g", schema_to_file(k, *(const float *)f, unit)); break;
    }
    if (k->unit == SCHEMA_LENGTH) nacre_sb_printf(b, " %s", u);
    if (k->unit == SCHEMA_PER_LENGTH) nacre_sb_printf(b, " /%s", u);
    if (k->summary == SCHEMA_S_TOTAL) nacre_sb_printf(b, " (total %g %s)", schema_to_file(k, total, unit), u);
}

/* Layer i's keys after its label, each as its row's summary column says. */
static void sb_layer_keys(nacre_sbuf *b, const nacre_material *m, int i, double unit, const char *u)
{
    const nacre_layer *L = &m->layers[i];
    int n;
    const schema_key *k = schema_group_keys(SCHEMA_LAYER, &n);
    bool shown = false; /* the key before */
    for (int j = 0; j < n; j++, k++) {
        double total = 0;
        if (k->summary == SCHEMA_S_TOTAL)
            for (int l = 0; l <= i; l++) total += *(const float *)schema_field_c(k, &m->layers[l]);
        switch (k->summary) {
        case SCHEMA_S_NONE: break;
        case SCHEMA_S_TIMES:
            if (shown) nacre_sb_printf(b, " x%g", schema_to_file(k, *(const float *)schema_field_c(k, L), unit));
            break;
        case SCHEMA_S_SET:
            if (!(shown = layer_key_set(k, L, unit))) break;
            /* fall through */
        default:
            nacre_sb_printf(b, "  %s ", k->key);
            sb_layer_value(b, k, L, unit, u, total);
            shown = true;
        }
    }
}

/* What a scattering gap above layer i derives (nacre/optics.h), on a line of its own under the
 * layer's; nothing for a gap without sigma_s, so hand-authored materials summarize as before. */
static void sb_gap_optics(nacre_sbuf *b, const nacre_material *m, int i, double unit, const char *u)
{
    nacre_gap_optics o;
    nacre_material_gap_optics(m, i, &o);
    if (!o.derived) return;
    double r[3], T[3], a[3];
    for (int c = 0; c < 3; c++) r[c] = o.light_radius_m[c] / unit, T[c] = o.slab[c].T, a[c] = o.absorption[c] * unit;
    nacre_sb_printf(b, "gap medium (derived): reflectance (glow) [%.4g %.4g %.4g], transmittance [%.4g %.4g %.4g] "
                       "(absorption [%.4g %.4g %.4g] /%s), light radius [%.4g %.4g %.4g] %s, albedo [%.3g %.3g %.3g]",
                    o.glow[0], o.glow[1], o.glow[2], T[0], T[1], T[2], a[0], a[1], a[2], u, r[0], r[1], r[2], u,
                    o.albedo[0], o.albedo[1], o.albedo[2]);
}

int nacre_material_gap_summary(const nacre_material *m, int k, char *buf, size_t len)
{
    nacre_sbuf b = {buf, len, 0};
    if (buf && len) buf[0] = '\0';
    if (!m || k < 0 || k >= m->layer_count) return 0;
    sb_gap_optics(&b, m, k, m->unit_m > 0 ? m->unit_m : 1.0, m->units ? m->units : "m");
    return nacre_sb_length(&b);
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
    if (m->specular_model == NACRE_SPECULAR_GGX)
        nacre_sb_printf(&b, "  specular ggx (roughness %g, metallic %g)", m->specular_roughness, m->specular_metallic);
    else if (m->specular_strength > 0)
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
    sb_triple(&b, schema_find(SCHEMA_TOP, "blur_per_depth"), m->blur_per_depth, unit);
    if (m->blur_law == NACRE_BLUR_LAW_DEPTH) nacre_sb_printf(&b, " (of the depth, however sliced)");
    if (m->interreflection) nacre_sb_printf(&b, ", interreflection on");
    if (m->emission[0] > 0 || m->emission[1] > 0 || m->emission[2] > 0)
        nacre_sb_printf(&b, ", emission %g %g %g%s", m->emission[0], m->emission[1], m->emission[2],
                        m->emission_path ? " x map" : "");
    if (m->metallic_roughness_path) nacre_sb_printf(&b, ", metallic-roughness map");
    if (m->occlusion_path) nacre_sb_printf(&b, ", occlusion map x%g", m->occlusion_strength);
    /* Only when set, so the talk's materials summarize as they always have. */
    if (m->ior > 0) nacre_sb_printf(&b, ", ior %g, fresnel %s", m->ior, m->fresnel ? "on" : "off");
    nacre_sb_printf(&b, "\n");

    int name_w = 0, index_w = m->layer_count > 10 ? 2 : 1;
    for (int i = 0; i < m->layer_count; i++) {
        int w = m->layers[i].name ? (int)strlen(m->layers[i].name) + 2 : 1;
        if (w > name_w) name_w = w;
    }
    const char *tex[3 * NACRE_MAX_LAYERS + 3];
    int ntex = 0;
    bool derived = false;
    for (int i = 0; i < m->layer_count; i++) {
        const nacre_layer *L = &m->layers[i];
        char qname[80];
        if (L->name)
            snprintf(qname, sizeof qname, "\"%.60s\"", L->name);
        else
            snprintf(qname, sizeof qname, "-");
        nacre_sb_printf(&b, "    %*d %-*s", index_w, i, name_w, qname);
        sb_layer_keys(&b, m, i, unit, u);
        nacre_sb_printf(&b, "\n");
        nacre_gap_optics gap;
        nacre_material_gap_optics(m, i, &gap);
        if (gap.derived) {
            nacre_sb_printf(&b, "        ");
            sb_gap_optics(&b, m, i, unit, u);
            nacre_sb_printf(&b, "\n");
        }
        derived |= m->layers[i].sigma_s[0] > 0 || m->layers[i].sigma_s[1] > 0 || m->layers[i].sigma_s[2] > 0;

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
    const char *surface[] = {
#define SURFACE_PATH(f) m->f,
        NACRE_SURFACE_MAPS(SURFACE_PATH)
#undef SURFACE_PATH
    };
    for (size_t k = 0; k < sizeof surface / sizeof surface[0]; k++) {
        if (!surface[k]) continue;
        bool seen = false;
        for (int j = 0; j < ntex && !seen; j++) seen = !strcmp(tex[j], surface[k]);
        if (!seen) tex[ntex++] = surface[k];
    }
    double albedo[3];
    if (derived && nacre_material_stack_albedo(m, albedo))
        nacre_sb_printf(&b, "  stack albedo (two-flux, adding%s, face on): [%.4g %.4g %.4g]\n",
                        m->ior > 0 ? ", interface" : "", albedo[0], albedo[1], albedo[2]);
    nacre_sb_printf(&b, "  textures: %d\n", ntex);
    return nacre_sb_length(&b);
}

