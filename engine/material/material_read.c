/* material_read.c - the schema walk: a material file's tokens read through the key table
 * (material_schema.h) into a nacre_material. It only descends where the table allows, so deep or
 * wide values under unknown keys are rejected at the key, unvisited. Lengths are kept in file
 * units until the whole top-level object is read, since "units" may come after "layers". */
#define _POSIX_C_SOURCE 200809L

#include <stdlib.h>
#include <string.h>

#include "io.h"
#include "json.h"
#include "material_schema.h"
#include "text_file.h"

typedef struct reader {
    json_doc *d;
    const char *base_dir;
    int unit; /* index into the units key's names */
    /* Values in file units (lengths, per-length coefficients): row 0 the top-level keys, row
     * 1 + k layer k; by key within group; one component, or three for colours. */
    double len[1 + NACRE_MAX_LAYERS][JSON_MAX_KEYS][3];
} reader;

/* What the two-key rules of a layer need once the whole layer is read. */
typedef struct layer_extra {
    int base_channels;
    size_t opacity_off, scale_off;
    bool has_scale;
    double scale;
} layer_extra;

/* Whether k's stored value waits for the file's units. */
static bool per_unit(const schema_key *k) { return k->unit == SCHEMA_LENGTH || k->unit == SCHEMA_PER_LENGTH; }

static int slot_of(const schema_key *k)
{
    int n;
    return (int)(k - schema_group_keys(k->group, &n));
}

/* A texture path (the caller has checked it is a string): resolved, opened, located. */
/* Here, below material.c and material_write.c, which use it too. */
bool nacre_material_path_is_gltf(const char *path)
{
    return path && (!strcmp(path, NACRE_GLTF_BASE_COLOR) || !strcmp(path, NACRE_GLTF_NORMAL) ||
                    !strcmp(path, NACRE_GLTF_METALLIC_ROUGHNESS) || !strcmp(path, NACRE_GLTF_OCCLUSION) ||
                    !strcmp(path, NACRE_GLTF_EMISSIVE));
}

static nacre_result read_texture(reader *r, int i, char **path, nacre_srcloc *loc, int *channels)
{
    json_doc *d = r->d;
    size_t off = json_off(d, i);
    char *rel = json_decode(d, i);
    if (!rel) return json_oom(d);
    if (!*rel) {
        free(rel);
        return json_error(d, off, "empty texture path");
    }
    if (!strncmp(rel, "gltf:", 5)) {
        /* A map of the glTF material this one replaces: kept as written, resolved per scene object. */
        nacre_result res = NACRE_OK;
        if (!nacre_material_path_is_gltf(rel)) {
            char shown[256];
            res = json_error(d, off, "unknown glTF texture \"%s\" (use \"%s\", \"%s\", \"%s\", \"%s\" or \"%s\")",
                             json_show(rel, strlen(rel), shown, sizeof shown), NACRE_GLTF_BASE_COLOR, NACRE_GLTF_NORMAL,
                             NACRE_GLTF_METALLIC_ROUGHNESS, NACRE_GLTF_OCCLUSION, NACRE_GLTF_EMISSIVE);
            free(rel);
            return res;
        }
        free(*path);
        *path = rel;
        *loc = json_loc(d, off);
        if (channels) *channels = 4; /* whether it has alpha is checked where the glTF is known */
        return NACRE_OK;
    }
    char *full = nacre_resolve_path(r->base_dir, rel);
    if (!full) {
        free(rel);
        return json_oom(d);
    }
    int w = 0, h = 0, ch = 0;
    char why[512] = "";
    if (nacre_io_image_info(full, &w, &h, &ch, why, sizeof why) != 0) {
        /* One line: OpenImageIO's reasons sometimes end in or contain newlines. */
        why[sizeof why - 1] = '\0';
        for (char *q = why; *q; q++)
            if (*q == '\n' || *q == '\r') *q = ' ';
        size_t n = strlen(why);
        while (n && why[n - 1] == ' ') why[--n] = '\0';
        char shown[256];
        nacre_result res = json_error(d, off, "cannot read texture \"%s\": %s",
                                      json_show(rel, strlen(rel), shown, sizeof shown), n ? why : "unknown error");
        free(rel);
        free(full);
        return res;
    }
    free(rel);
    free(*path); /* none: duplicate keys are errors; kept for safety */
    *path = full;
    *loc = json_loc(d, off);
    if (channels) *channels = ch;
    return NACRE_OK;
}

/* A string that must be one of k's names: its index in *out. */
static nacre_result read_name(json_doc *d, const schema_key *k, int i, int *out)
{
    char *s = NULL;
    nacre_result res = json_string(d, i, &s);
    if (res) return res;
    *out = -1;
    for (int j = 0; j < k->name_count; j++)
        if (!strcmp(s, k->names[j])) *out = j;
    if (*out < 0) {
        char choices[256], shown[96];
        schema_choices(k, "\"", choices, sizeof choices);
        res = json_error(d, json_off(d, i), "\"%s\" must be one of %s, got \"%s\"", k->key, choices,
                         json_show(s, strlen(s), shown, sizeof shown));
    }
    free(s);
    return res;
}

static nacre_result read_int(json_doc *d, const schema_key *k, int i, int *out)
{
    int n;
    nacre_result res = json_int(d, i, k->key, &n);
    if (res) return res;
    char raw[64], choices[256];
    if (k->ints) {
        for (int j = 0; j < k->int_count; j++)
            if (n == k->ints[j]) return *out = n, NACRE_OK;
        schema_choices(k, "", choices, sizeof choices);
        return json_error(d, json_off(d, i), "\"%s\" must be one of %s, got %s", k->key, choices,
                          json_raw(d, i, raw, sizeof raw));
    }
    if (n < k->lo || n > k->hi || ((k->flags & SCHEMA_POW2) && (n & (n - 1))))
        return json_error(d, json_off(d, i), "\"%s\" must be %sin [%.10g, %.10g], got %s", k->key,
                          k->flags & SCHEMA_POW2 ? "a power of two " : "", k->lo, k->hi,
                          json_raw(d, i, raw, sizeof raw));
    *out = n;
    return NACRE_OK;
}

static nacre_result read_object(reader *r, schema_group g, int obj, void *base, int layer,
                                layer_extra *x);

static nacre_result read_layers(reader *r, const schema_key *k, int vi, nacre_material *m)
{
    json_doc *d = r->d;
    size_t off = json_off(d, vi);
    json_kind kd = json_kind_of(d, vi);
    if (kd != JSON_ARRAY) return json_error(d, off, "expected an array of layers, got %s", json_kind_name(kd));
    /* The size is known before any element is looked at. */
    int n = json_size(d, vi);
    if (n == 0) return json_error(d, off, "\"%s\" is empty (at least %.10g layer is required)", k->key, k->lo);
    if (n > k->hi) return json_error(d, off, "too many layers: %d (the maximum is %.10g)", n, k->hi);
    nacre_result res = NACRE_OK;
    for (int li = 0, e = vi + 1; li < n && !res; li++, e = json_skip(d, e)) {
        json_kind ke = json_kind_of(d, e);
        nacre_layer *L = &m->layers[li];
        memset(L, 0, sizeof *L);
        schema_defaults(SCHEMA_LAYER, L);
        m->layer_count = li + 1; /* so destroy frees what this layer holds */
        if (ke != JSON_OBJECT) {
            res = json_error(d, json_off(d, e), "expected a layer object, got %s", json_kind_name(ke));
        } else {
            layer_extra x = {0};
            res = read_object(r, SCHEMA_LAYER, e, L, li, &x);
        }
    }
    return res;
}

/* The value of key k (token vi, its key at ki) into base. */
static nacre_result read_value(reader *r, const schema_key *k, int ki, int vi, void *base, int layer,
                               layer_extra *x)
{
    json_doc *d = r->d;
    json_kind kd = json_kind_of(d, vi);
    size_t off = json_off(d, vi);
    void *f = schema_field(k, base);
    nacre_layer *L = base; /* for the layer types only */
    double v = 0, rgb[3] = {0};
    char raw[64];
    nacre_result res = NACRE_OK;
    int n = 0;
    switch (k->type) {
    case SCHEMA_VERSION: return NACRE_OK; /* checked first */
    case SCHEMA_STRING: return json_string(d, vi, (char **)f);
    case SCHEMA_ENUM:
        if (!(res = read_name(d, k, vi, &n))) *(int *)f = n;
        return res;
    case SCHEMA_UNITS: return read_name(d, k, vi, &r->unit);
    case SCHEMA_INT: return read_int(d, k, vi, (int *)f);
    case SCHEMA_NUMBER:
        if ((res = json_number(d, vi, &v))) return res;
        if (!((k->flags & SCHEMA_OR_ZERO) && v == 0)) {
            if (k->flags & SCHEMA_OR_ZERO) {
                if (v < k->lo || v > k->hi)
                    return json_error(d, off, "\"%s\" must be 0 (off) or in [%.10g, %.10g], got %s", k->key, k->lo,
                                      k->hi, json_raw(d, vi, raw, sizeof raw));
            } else if ((res = json_number_in(d, vi, k->key, k->lo, k->hi, &v))) {
                return res;
            }
        }
        if ((k->flags & SCHEMA_ZERO_ON_LAYER0) && layer == 0 && v != 0)
            return json_error(d, off, "layer 0 is the outer surface; its \"%s\" must be 0, got %s", k->key,
                              json_raw(d, vi, raw, sizeof raw));
        if (per_unit(k)) r->len[layer + 1][slot_of(k)][0] = v;
        else *(float *)f = (float)v;
        return NACRE_OK;
    case SCHEMA_BOOL:
        if (kd != JSON_BOOL) return json_error(d, off, "expected true or false, got %s", json_kind_name(kd));
        *(bool *)f = json_is_true(d, vi);
        return NACRE_OK;
    case SCHEMA_GREY_RGB:
        if (kd == JSON_NUMBER) {
            res = json_number_in(d, vi, k->key, k->lo, k->hi, &v);
            rgb[0] = rgb[1] = rgb[2] = v;
        } else if (kd == JSON_ARRAY) {
            res = json_rgb(d, vi, k->key, k->lo, k->hi, rgb);
        } else {
            return json_error(d, off, "expected a number or an [r, g, b] array, got %s", json_kind_name(kd));
        }
        break;
    case SCHEMA_RGB:
        if (kd != JSON_ARRAY) return json_error(d, off, "expected an [r, g, b] array, got %s", json_kind_name(kd));
        res = json_rgb(d, vi, k->key, k->lo, k->hi, rgb);
        break;
    case SCHEMA_COLOUR_MAP:
        if (kd == JSON_STRING) {
            if (!(res = read_texture(r, vi, &L->base_path, &L->base_loc, &x->base_channels)))
                L->base_source = NACRE_SOURCE_MAP;
            return res;
        }
        if (kd != JSON_ARRAY)
            return json_error(d, off, "expected a texture path or an [r, g, b] array, got %s", json_kind_name(kd));
        res = json_rgb(d, vi, k->key, k->lo, k->hi, rgb);
        L->base_loc = json_loc(d, off);
        break;
    case SCHEMA_OPACITY: {
        x->opacity_off = off;
        if (kd == JSON_NUMBER) {
            if (!(res = json_number_in(d, vi, k->key, k->lo, k->hi, &v))) *(float *)f = (float)v;
            L->opacity_loc = json_loc(d, off);
            return res;
        }
        if (kd != JSON_STRING)
            return json_error(d, off, "expected a number, a texture path or \"base.a\", got %s", json_kind_name(kd));
        char *s = NULL;
        if ((res = json_string(d, vi, &s))) return res;
        bool alpha = !strcmp(s, "base.a");
        free(s);
        if (alpha) {
            L->opacity_source = NACRE_SOURCE_BASE_ALPHA;
            L->opacity_loc = json_loc(d, off);
        } else if (!(res = read_texture(r, vi, &L->opacity_path, &L->opacity_loc, NULL))) {
            L->opacity_source = NACRE_SOURCE_MAP;
        }
        return res;
    }
    case SCHEMA_SCALE:
        res = json_number_in(d, vi, k->key, k->lo, k->hi, &x->scale);
        x->has_scale = true;
        x->scale_off = json_off(d, ki);
        return res;
    case SCHEMA_TEXTURE:
        if (kd != JSON_STRING) return json_error(d, off, "expected a texture path, got %s", json_kind_name(kd));
    {
        nacre_srcloc surface_loc; /* the surface's maps keep no location: only a layer's normal map does */
        return read_texture(r, vi, (char **)f, k->group == SCHEMA_LAYER ? &L->normal_loc : &surface_loc, NULL);
    }
    case SCHEMA_OBJECT: {
        if (kd == JSON_OBJECT) return read_object(r, SCHEMA_SPECULAR, vi, base, -1, NULL);
        if (kd != JSON_NUMBER) return json_error(d, off, "expected a number or an object, got %s", json_kind_name(kd));
        /* A number is the group's first key (the strength), checked under this key's name. */
        const schema_key *first = schema_group_keys(SCHEMA_SPECULAR, &n);
        if (!(res = json_number_in(d, vi, k->key, first->lo, first->hi, &v)))
            *(float *)schema_field(first, base) = (float)v;
        return res;
    }
    case SCHEMA_LAYERS: return read_layers(r, k, vi, base);
    }
    /* The colours: each component through the key's conversion. */
    if (!res)
        for (int c = 0; c < 3; c++) {
            if (per_unit(k)) r->len[layer + 1][slot_of(k)][c] = rgb[c];
            else ((float *)f)[c] = schema_to_stored(k, rgb[c], 0);
        }
    return res;
}

/* The rules of a layer that involve two keys, once it is all read. */
static nacre_result layer_rules(json_doc *d, nacre_layer *L, const layer_extra *x)
{
    if (L->opacity_source == NACRE_SOURCE_BASE_ALPHA) {
        if (L->base_source != NACRE_SOURCE_MAP)
            return json_error(d, x->opacity_off, "\"opacity\": \"base.a\" needs \"base\" to be a texture");
        if (x->base_channels != 2 && x->base_channels < 4)
            return json_error(d, x->opacity_off,
                              "\"opacity\": \"base.a\" but the base texture has no alpha channel (%d channels)",
                              x->base_channels);
    }
    if (x->has_scale) {
        if (L->opacity_source == NACRE_SOURCE_CONSTANT)
            return json_error(d, x->scale_off, "\"opacity_scale\" needs \"opacity\" to be a texture or \"base.a\"");
        L->opacity = (float)x->scale;
    }
    return NACRE_OK;
}

/* A true setting whose key names another (`needs`) that is 0: an error at the setting's key. */
static nacre_result needs_rules(json_doc *d, const schema_key *keys, int count, const void *base,
                                const json_members *mem)
{
    for (int i = 0; i < count; i++) {
        const schema_key *k = &keys[i];
        if (!k->needs || !*(const bool *)schema_field_c(k, base)) continue;
        const schema_key *n = schema_find(k->group, k->needs);
        if (*(const float *)schema_field_c(n, base) == 0)
            return json_error(d, mem->seen_off[i], "\"%s\": true needs \"%s\" (a number in [%.10g, %.10g])", k->key,
                              n->key, n->lo, n->hi);
    }
    return NACRE_OK;
}

/* Every member of the object through group g's keys. Unknown and repeated keys are errors at
 * the key; a missing required key at the object's '{'. */
static nacre_result read_object(reader *r, schema_group g, int obj, void *base, int layer, layer_extra *x)
{
    json_doc *d = r->d;
    int count;
    const schema_key *keys = schema_group_keys(g, &count);
    json_members mem;
    json_members_begin(&mem, d, obj);
    int ki, vi;
    while (json_members_next(&mem, d, &ki, &vi)) {
        char *name = json_decode(d, ki);
        if (!name) return json_oom(d);
        const schema_key *k = schema_find(g, name);
        nacre_result res;
        if (!k) {
            char shown[96];
            const char *noun = schema_group_noun(g);
            res = json_error(d, json_off(d, ki), "unknown %s%skey \"%s\"", noun, *noun ? " " : "",
                             json_show(name, strlen(name), shown, sizeof shown));
        } else {
            res = json_members_once(&mem, d, slot_of(k), ki, k->key);
        }
        free(name);
        if (!res) res = read_value(r, k, ki, vi, base, layer, x);
        if (res) return res;
    }
    for (int i = 0; i < count; i++)
        if ((keys[i].flags & SCHEMA_REQUIRED) && !(mem.seen & (1u << i)))
            return json_error(d, json_off(d, obj), "missing required key \"%s\"", keys[i].key);
    return g == SCHEMA_LAYER ? layer_rules(d, base, x) : needs_rules(d, keys, count, base, &mem);
}

/* The value of the top level's member called `key` (*vi), or *vi = -1 where there is none: read
 * ahead of the rest, for the version and the defaults that depend on it. */
static nacre_result top_member(json_doc *d, const char *key, int *vi)
{
    json_members mem;
    json_members_begin(&mem, d, 0);
    int ki, v;
    *vi = -1;
    while (json_members_next(&mem, d, &ki, &v)) {
        char *name = json_decode(d, ki);
        if (!name) return json_oom(d);
        bool is = !strcmp(name, key);
        free(name);
        if (is) {
            *vi = v;
            break;
        }
    }
    return NACRE_OK;
}

/* The version comes first: a newer file's other keys may mean nothing to this reader. */
static nacre_result check_version(json_doc *d, int *version)
{
    int count, vi;
    const schema_key *k = schema_group_keys(SCHEMA_TOP, &count);
    while (k->type != SCHEMA_VERSION) k++;
    nacre_result res = top_member(d, k->key, &vi);
    if (res) return res;
    if (vi < 0) return json_error(d, json_off(d, 0), "missing required key \"%s\"", k->key);
    int v;
    if ((res = json_int(d, vi, k->key, &v))) return res;
    if (v < k->lo || v > k->hi) {
        char raw[64];
        return json_error(d, json_off(d, vi), "unsupported format version %s (this build reads versions %.10g to %.10g)",
                          json_raw(d, vi, raw, sizeof raw), k->lo, k->hi);
    }
    *version = v;
    return NACRE_OK;
}

nacre_result material_read(json_doc *d, const char *base_dir, nacre_material *m)
{
    json_kind k0 = json_kind_of(d, 0);
    if (k0 != JSON_OBJECT)
        return json_error(d, json_off(d, 0), "the top level must be an object, got %s", json_kind_name(k0));
    int version = 0, ior_at = -1, fresnel_at = -1;
    nacre_result res = check_version(d, &version);
    if (!res) res = top_member(d, "ior", &ior_at);
    if (!res) res = top_member(d, "fresnel", &fresnel_at);
    if (res) return res;
    bool has_ior = ior_at >= 0, has_fresnel = fresnel_at >= 0;
    /* Format 2's interface by default (material_schema.h), before the keys that may name it. */
    if (version >= 2 && !has_ior) m->ior = SCHEMA_V2_IOR;

    reader *r = calloc(1, sizeof *r);
    if (!r) return json_oom(d);
    *r = (reader){.d = d, .base_dir = base_dir, .unit = schema_default_unit()};
    const schema_group groups[2] = {SCHEMA_TOP, SCHEMA_LAYER};
    for (int row = 0; row <= NACRE_MAX_LAYERS; row++) {
        int n;
        const schema_key *k = schema_group_keys(groups[row > 0], &n);
        for (int i = 0; i < n; i++)
            for (int c = 0; c < 3; c++) r->len[row][i][c] = k[i].def[c];
    }
    if (!(res = read_object(r, SCHEMA_TOP, 0, m, -1, NULL))) {
        m->version = version;
        if (version >= 2 && !has_fresnel) m->fresnel = m->ior > 0;
        char *units = strdup(schema_find(SCHEMA_TOP, "units")->names[r->unit]);
        if (!units) res = json_oom(d);
        free(m->units);
        m->units = units;
        double metres = schema_unit_metres(r->unit);
        m->unit_m = (float)metres;
        for (int row = 0; row <= m->layer_count; row++) {
            int n;
            const schema_key *k = schema_group_keys(groups[row > 0], &n);
            void *base = row ? (void *)&m->layers[row - 1] : (void *)m;
            for (int i = 0; i < n; i++) {
                if (!per_unit(&k[i])) continue;
                int comps = k[i].type == SCHEMA_NUMBER ? 1 : 3;
                for (int c = 0; c < comps; c++)
                    ((float *)schema_field(&k[i], base))[c] = schema_to_stored(&k[i], r->len[row][i][c], metres);
            }
        }
    }
    free(r);
    return res;
}
