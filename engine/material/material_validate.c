/* material_validate.c - nacre_material_validate: a material in memory against the key table
 * (material_schema.h), in the stored space. Every range is the file's, carried through the
 * key's conversion (sRGB decode, metres of the material's unit), so whatever the parser
 * accepts validates and whatever validates the writer can write, the light-map size aside:
 * through the API it may be any size from the table's api_lo up to the device's limit. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "error.h"
#include "material_schema.h"

/* "layer 1 depth (depth_m)", "specular strength (specular_strength)", "ambient (ambient[2])". */
static const char *name_of(const schema_key *k, int layer, int comp, char *buf, size_t len)
{
    char field[64];
    if (comp >= 0) snprintf(field, sizeof field, "%s[%d]", k->field, comp);
    else snprintf(field, sizeof field, "%s", k->field);
    char where[32] = "";
    if (layer >= 0) snprintf(where, sizeof where, "layer %d ", layer);
    else if (k->group == SCHEMA_SPECULAR) snprintf(where, sizeof where, "%s ", schema_group_noun(k->group));
    bool same = !strcmp(field, k->key);
    snprintf(buf, len, "%s%s%s%s%s", where, k->key, same ? "" : " (", same ? "" : field, same ? "" : ")");
    return buf;
}

/* A stored float against the file's range carried into the stored space; false for NaN. */
static nacre_result check_float(const schema_key *k, float v, int layer, int comp, const char *units,
                                double metres, nacre_error *err)
{
    float lo = schema_to_stored(k, k->lo, metres), hi = schema_to_stored(k, k->hi, metres);
    if (v >= lo && v <= hi) return NACRE_OK;
    char name[128];
    name_of(k, layer, comp, name, sizeof name);
    if (k->unit == SCHEMA_LENGTH)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "material: %s is %g m, outside [%g, %g] m ([%.10g, %.10g] %s)", name, v, lo, hi, k->lo,
                         k->hi, units);
    if (k->unit == SCHEMA_PER_LENGTH)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "material: %s is %g per m, outside [%g, %g] per m ([%.10g, %.10g] per %s)", name, v, lo, hi,
                         k->lo, k->hi, units);
    return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: %s is %g, outside [%g, %g]", name, v, lo, hi);
}

static nacre_result check_int(const schema_key *k, int v, nacre_error *err)
{
    char allowed[160];
    if (k->ints) {
        for (int i = 0; i < k->int_count; i++)
            if (v == k->ints[i]) return NACRE_OK;
        schema_choices(k, "", allowed, sizeof allowed);
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: %s is %d; it must be one of %s", k->field, v,
                         allowed);
    }
    bool pow2 = k->flags & SCHEMA_POW2;
    if (k->flags & SCHEMA_API_WIDER) {
        if (v >= k->api_lo) return NACRE_OK;
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "material: %s is %d; it must be at least %.10g (in files %sin [%.10g, %.10g])", k->field, v,
                         k->api_lo, pow2 ? "a power of two " : "", k->lo, k->hi);
    }
    if (v >= k->lo && v <= k->hi && !(pow2 && (v & (v - 1)))) return NACRE_OK;
    return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: %s is %d; it must be %sin [%.10g, %.10g]", k->field,
                     v, pow2 ? "a power of two " : "", k->lo, k->hi);
}

static nacre_result check_group(const nacre_material *m, schema_group g, const void *base, int layer,
                                nacre_error *err);

static nacre_result check_key(const nacre_material *m, const schema_key *k, const void *base, int layer,
                              nacre_error *err)
{
    const void *f = schema_field_c(k, base);
    const nacre_layer *L = base; /* for the layer types only */
    int unit = schema_unit_index(m->units);
    double metres = unit >= 0 ? schema_unit_metres(unit) : 1.0;
    nacre_result r = NACRE_OK;
    switch (k->type) {
    case SCHEMA_VERSION:
        if (*(const int *)f >= k->lo && *(const int *)f <= k->hi) return NACRE_OK;
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "material: %s is %d; this build reads versions %.10g to %.10g", k->field, *(const int *)f,
                         k->lo, k->hi);
    case SCHEMA_INT: return check_int(k, *(const int *)f, err);
    case SCHEMA_ENUM: {
        int v = *(const int *)f;
        if (v >= 0 && v < k->name_count) return NACRE_OK;
        char names[160];
        schema_choices(k, "", names, sizeof names);
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: %s mode %d is not one of 0..%d (%s)", k->field,
                         v, k->name_count - 1, names);
    }
    case SCHEMA_UNITS: {
        char names[160];
        schema_choices(k, "\"", names, sizeof names);
        if (unit < 0)
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: %s is %s%s%s; it must be one of %s",
                             k->field, m->units ? "\"" : "", m->units ? m->units : "NULL", m->units ? "\"" : "",
                             names);
        if (m->unit_m != (float)metres)
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: unit_m is %g, but units \"%s\" is %g m",
                             m->unit_m, m->units, metres);
        return NACRE_OK;
    }
    case SCHEMA_OPACITY: r = check_float(k, *(const float *)f, layer, -1, m->units, metres, err); break;
    case SCHEMA_NUMBER:
        if ((k->flags & SCHEMA_OR_ZERO) && *(const float *)f == 0) return NACRE_OK; /* the setting off */
        if ((r = check_float(k, *(const float *)f, layer, -1, m->units, metres, err))) return r;
        if ((k->flags & SCHEMA_ZERO_ON_LAYER0) && layer == 0 && *(const float *)f != 0)
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                             "material: layer 0 is the outer surface; its %s must be 0, got %g", k->field,
                             *(const float *)f);
        return NACRE_OK;
    case SCHEMA_GREY_RGB:
    case SCHEMA_RGB:
    case SCHEMA_COLOUR_MAP:
        for (int c = 0; c < 3 && !r; c++)
            r = check_float(k, ((const float *)f)[c], layer, c, m->units, metres, err);
        break;
    case SCHEMA_OBJECT: return check_group(m, SCHEMA_SPECULAR, base, -1, err);
    case SCHEMA_LAYERS:
        if (m->layer_count < k->lo || m->layer_count > k->hi)
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: %s is %d; it must be in [%.10g, %.10g]",
                             k->field, m->layer_count, k->lo, k->hi);
        for (int i = 0; i < m->layer_count && !r; i++) r = check_group(m, SCHEMA_LAYER, &m->layers[i], i, err);
        return r;
    case SCHEMA_BOOL:
        if (k->needs && *(const bool *)f && *(const float *)schema_field_c(schema_find(k->group, k->needs), base) == 0)
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: %s is true, which needs %s in [%.10g, %.10g]",
                             k->field, k->needs, schema_find(k->group, k->needs)->lo, schema_find(k->group, k->needs)->hi);
        return NACRE_OK;
    default: return NACRE_OK; /* strings, the normal map, the shared opacity field */
    }
    if (r) return r;
    /* Where the colour and the opacity come from. */
    if (k->type == SCHEMA_COLOUR_MAP) {
        if (L->base_source != NACRE_SOURCE_CONSTANT && L->base_source != NACRE_SOURCE_MAP)
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                             "material: layer %d base_source %d is not a constant or a map", layer,
                             (int)L->base_source);
        if (L->base_source == NACRE_SOURCE_MAP && !L->base_path)
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                             "material: layer %d base is a map without a base_path", layer);
    }
    if (k->type == SCHEMA_OPACITY) {
        if ((unsigned)L->opacity_source > NACRE_SOURCE_BASE_ALPHA)
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                             "material: layer %d opacity_source %d is not one of 0..%d", layer,
                             (int)L->opacity_source, NACRE_SOURCE_BASE_ALPHA);
        if (L->opacity_source == NACRE_SOURCE_MAP && !L->opacity_path)
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                             "material: layer %d opacity is a map without an opacity_path", layer);
        if (L->opacity_source == NACRE_SOURCE_BASE_ALPHA && L->base_source != NACRE_SOURCE_MAP)
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                             "material: layer %d opacity is the base's alpha, but base is not a map", layer);
    }
    return NACRE_OK;
}

static nacre_result check_group(const nacre_material *m, schema_group g, const void *base, int layer,
                                nacre_error *err)
{
    int n;
    const schema_key *k = schema_group_keys(g, &n);
    for (int i = 0; i < n; i++) {
        nacre_result r = check_key(m, &k[i], base, layer, err);
        if (r) return r;
    }
    /* A scattering gap derives its glow (nacre/optics.h): a hand-set one would be a second. */
    const nacre_layer *L = base;
    if (g == SCHEMA_LAYER && (L->sigma_s[0] > 0 || L->sigma_s[1] > 0 || L->sigma_s[2] > 0) &&
        (L->glow[0] > 0 || L->glow[1] > 0 || L->glow[2] > 0))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "material: layer %d gives both sigma_s and glow; a scattering gap's glow is derived from its "
                         "medium, so give one of the two", layer);
    return NACRE_OK;
}

nacre_result nacre_material_validate(const nacre_material *m, nacre_error *err)
{
    if (!m) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_validate: the material is NULL");
    return check_group(m, SCHEMA_TOP, m, -1, err);
}
