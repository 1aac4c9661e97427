/* material_schema.c - the one table of material keys (the rows of nacre/material_keys.def) and
 * what follows from a row of it: the lookups, the conversion between file and stored values, the
 * defaults (material_schema.h). */
#include "material_schema.h"

#include <stdio.h>
#include <string.h>

#include "nacre/util.h"

#define COUNT(a) ((int)(sizeof(a) / sizeof *(a)))

static const char *const lighting_names[] = {"lightmap", "normal-taps", "blurred-normal"};
static const int taps_allowed[] = {1, 4, 8, 12, 16, 32, 64};
static const char *const blur_law_names[] = {"gap", "depth"};
static const char *const propagation_names[] = {"disc", "gaussian", "pyramid"};
static const char *const base_blur_names[] = {"taps", "pyramid"};
static const char *const specular_model_names[] = {"blinn_phong", "ggx"};
static const char *const wrap_names[] = {"repeat", "clamp", "mirror"};
static const char *const filter_names[] = {"linear", "nearest"};
static const char *const minify_names[] = {"mipmaps", "base"};
static const char *const unit_names[] = {"m", "cm", "mm", "um"};
static const double unit_metres[] = {1.0, 0.01, 0.001, 1e-6};

_Static_assert(COUNT(lighting_names) == NACRE_LIGHTING_COUNT, "a name for every lighting mode");
_Static_assert(COUNT(unit_names) == COUNT(unit_metres), "metres for every unit");
_Static_assert(COUNT(blur_law_names) == NACRE_BLUR_LAW_COUNT, "a name for every blur law");
_Static_assert(COUNT(propagation_names) == NACRE_PROPAGATION_COUNT, "a name for every propagation");
_Static_assert(COUNT(base_blur_names) == NACRE_BASE_BLUR_COUNT, "a name for every base blur");
_Static_assert(COUNT(specular_model_names) == NACRE_SPECULAR_MODEL_COUNT, "a name for every specular model");
_Static_assert(COUNT(wrap_names) == NACRE_WRAP_COUNT && COUNT(filter_names) == NACRE_FILTER_COUNT &&
                   COUNT(minify_names) == NACRE_MINIFY_COUNT && sizeof(nacre_wrap) == sizeof(int) &&
                   sizeof(nacre_filter) == sizeof(int) && sizeof(nacre_minify) == sizeof(int),
               "a name for every sampler mode, stored as int");
/* SCHEMA_ENUM members are read and written as int. */
_Static_assert(sizeof(nacre_lighting) == sizeof(int) && sizeof(nacre_blur_law) == sizeof(int) &&
                   sizeof(nacre_propagation) == sizeof(int) && sizeof(nacre_base_blur) == sizeof(int) &&
                   sizeof(nacre_specular_model) == sizeof(int),
               "enums as int");

/* The rows of nacre/material_keys.def. A member's offset in the struct its group lives in. */
#define UNPAREN(...) __VA_ARGS__
#define GROUP_TYPE_TOP nacre_material
#define GROUP_TYPE_SPECULAR nacre_material
#define GROUP_TYPE_LAYER nacre_layer
#define GROUP_TYPE(g) GROUP_TYPE_##g
#define OFFSET_F1(g, f) offsetof(GROUP_TYPE(g), f)
#define OFFSET_F3(g, f) offsetof(GROUP_TYPE(g), f)
#define OFFSET_OWN(g, f) offsetof(GROUP_TYPE(g), f)
#define OFFSET_NONE(g, f) 0

static const schema_key table[] = {
#define NACRE_KEY(group_, key_, field_, type_, unit_, lo_, hi_, flags_, def_, shape_, gpu_, widget_, summary_, \
                  extra_, doc_)                                                                              \
    {.key = key_, .group = SCHEMA_##group_, .type = SCHEMA_##type_, .unit = SCHEMA_##unit_, .field = #field_,     \
     .offset = OFFSET_##shape_(group_, field_), .lo = lo_, .hi = hi_, .flags = flags_, .def = {UNPAREN def_},     \
     .summary = SCHEMA_##summary_, .gpu = SCHEMA_##gpu_, .doc = doc_, UNPAREN extra_},
#include "nacre/material_keys.def"
#undef NACRE_KEY
};

/* A row's shape is its member's type: F1 a float, F3 a float[3] (nacre/material.h declares the
 * layer's; the top-level ones are written by hand, and held to their rows here). */
#define SHAPE_F1(g, f) _Static_assert(_Generic(((GROUP_TYPE(g) *)0)->f, float: 1, default: 0), #f " is a float");
#define SHAPE_F3(g, f) \
    _Static_assert(_Generic(&((GROUP_TYPE(g) *)0)->f, float(*)[3]: 1, default: 0), #f " is a float[3]");
#define SHAPE_OWN(g, f)
#define SHAPE_NONE(g, f)
#define NACRE_KEY(group_, key_, field_, type_, unit_, lo_, hi_, flags_, def_, shape_, gpu_, widget_, summary_, \
                  extra_, doc_)                                                                              \
    SHAPE_##shape_(group_, field_)
#include "nacre/material_keys.def"
#undef NACRE_KEY

#define TABLE_COUNT COUNT(table)

const schema_key *schema_keys(int *count)
{
    *count = TABLE_COUNT;
    return table;
}

const schema_key *schema_group_keys(schema_group g, int *count)
{
    int first = 0;
    while (first < TABLE_COUNT && table[first].group != g) first++;
    int n = 0;
    while (first + n < TABLE_COUNT && table[first + n].group == g) n++;
    *count = n;
    return table + first;
}

const schema_key *schema_find(schema_group g, const char *name)
{
    int n;
    const schema_key *k = schema_group_keys(g, &n);
    for (int i = 0; i < n; i++)
        if (!strcmp(k[i].key, name)) return &k[i];
    return NULL;
}

const char *schema_group_noun(schema_group g)
{
    return g == SCHEMA_SPECULAR ? "specular" : g == SCHEMA_LAYER ? "layer" : "";
}

int schema_default_unit(void) { return (int)schema_find(SCHEMA_TOP, "units")->def[0]; }

int schema_unit_index(const char *units)
{
    for (int i = 0; units && i < COUNT(unit_names); i++)
        if (!strcmp(units, unit_names[i])) return i;
    return -1;
}

double schema_unit_metres(int unit) { return unit_metres[unit]; }

float schema_to_stored(const schema_key *k, double v, double metres)
{
    switch (k->unit) {
    case SCHEMA_SRGB: return (float)nacre_srgb_decode(v);
    case SCHEMA_LENGTH: return (float)(v * metres);
    case SCHEMA_PER_LENGTH: return (float)(v / metres);
    default: return (float)v;
    }
}

double schema_to_file(const schema_key *k, double stored, double metres)
{
    switch (k->unit) {
    case SCHEMA_SRGB: return nacre_srgb_encode(stored);
    case SCHEMA_LENGTH: return stored / metres;
    case SCHEMA_PER_LENGTH: return stored * metres;
    default: return stored;
    }
}

void *schema_field(const schema_key *k, void *base) { return (char *)base + k->offset; }

const void *schema_field_c(const schema_key *k, const void *base) { return (const char *)base + k->offset; }

void schema_defaults(schema_group g, void *base)
{
    int n;
    const schema_key *k = schema_group_keys(g, &n);
    double metres = schema_unit_metres(schema_default_unit());
    for (int i = 0; i < n; i++, k++) {
        void *f = schema_field(k, base);
        switch (k->type) {
        case SCHEMA_VERSION:
        case SCHEMA_INT: *(int *)f = (int)k->def[0]; break;
        case SCHEMA_ENUM: *(int *)f = (int)k->def[0]; break;
        case SCHEMA_BOOL: *(bool *)f = k->def[0] != 0; break;
        case SCHEMA_NUMBER:
        case SCHEMA_OPACITY: *(float *)f = schema_to_stored(k, k->def[0], metres); break;
        case SCHEMA_GREY_RGB:
        case SCHEMA_RGB:
        case SCHEMA_COLOUR_MAP:
            for (int c = 0; c < 3; c++) ((float *)f)[c] = schema_to_stored(k, k->def[c], metres);
            break;
        case SCHEMA_UNITS: ((nacre_material *)base)->unit_m = (float)metres; break;
        default: break; /* strings, the shared opacity field, the layers: set by their owners */
        }
    }
    if (g == SCHEMA_TOP) schema_defaults(SCHEMA_SPECULAR, base);
}

void schema_choices(const schema_key *k, const char *quote, char *buf, size_t len)
{
    size_t o = 0;
    buf[0] = '\0';
    int n = k->ints ? k->int_count : k->name_count;
    for (int i = 0; i < n && o < len; i++) {
        int w = k->ints ? snprintf(buf + o, len - o, "%s%d", i ? ", " : "", k->ints[i])
                        : snprintf(buf + o, len - o, "%s%s%s%s", i ? ", " : "", quote, k->names[i], quote);
        if (w > 0) o += (size_t)w;
    }
}
