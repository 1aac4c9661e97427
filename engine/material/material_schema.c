/* material_schema.c - the one table of material keys and what follows from a row of it: the
 * lookups, the conversion between file and stored values, the defaults (material_schema.h). */
#include "material_schema.h"

#include <stdio.h>
#include <string.h>

#include "nacre/util.h"

#define TOP(member) offsetof(nacre_material, member)
#define LAYER(member) offsetof(nacre_layer, member)
#define COUNT(a) ((int)(sizeof(a) / sizeof *(a)))

static const char *const lighting_names[] = {"lightmap", "normal-taps", "blurred-normal"};
static const int taps_allowed[] = {1, 4, 8, 12, 16, 32, 64};
static const char *const blur_law_names[] = {"gap", "depth"};
static const char *const propagation_names[] = {"disc", "gaussian", "pyramid"};
static const char *const base_blur_names[] = {"taps", "pyramid"};
static const char *const unit_names[] = {"m", "cm", "mm", "um"};
static const double unit_metres[] = {1.0, 0.01, 0.001, 1e-6};

_Static_assert(COUNT(lighting_names) == NACRE_LIGHTING_COUNT, "a name for every lighting mode");
_Static_assert(COUNT(unit_names) == COUNT(unit_metres), "metres for every unit");
_Static_assert(COUNT(blur_law_names) == NACRE_BLUR_LAW_COUNT, "a name for every blur law");
_Static_assert(COUNT(propagation_names) == NACRE_PROPAGATION_COUNT, "a name for every propagation");
_Static_assert(COUNT(base_blur_names) == NACRE_BASE_BLUR_COUNT, "a name for every base blur");
/* SCHEMA_ENUM members are read and written as int. */
_Static_assert(sizeof(nacre_lighting) == sizeof(int) && sizeof(nacre_blur_law) == sizeof(int) &&
                   sizeof(nacre_propagation) == sizeof(int) && sizeof(nacre_base_blur) == sizeof(int),
               "enums as int");

/* The docs' order within each group. */
static const schema_key table[] = {
    {.key = "nacre", .group = SCHEMA_TOP, .type = SCHEMA_VERSION, .field = "version", .offset = TOP(version),
     .lo = SCHEMA_FORMAT_VERSION, .hi = SCHEMA_FORMAT_VERSION, .flags = SCHEMA_REQUIRED,
     .def = {SCHEMA_FORMAT_VERSION}, .doc = "format version"},
    {.key = "name", .group = SCHEMA_TOP, .type = SCHEMA_STRING, .field = "name", .offset = TOP(name),
     .default_doc = "file name without directory and last extension (`heart.json` -> `heart`)",
     .doc = "shown in messages and summaries"},
    {.key = "lighting", .group = SCHEMA_TOP, .type = SCHEMA_ENUM, .field = "lighting",
     .offset = TOP(lighting), .names = lighting_names, .name_count = NACRE_LIGHTING_COUNT,
     .def = {NACRE_LIGHTING_LIGHTMAP},
     .doc = "how inner layers are lit: texture-space light maps propagated down the layers; Poisson taps "
            "of the outer normal map; a coarse mip of the outer normal map"},
    /* Files hold the sizes the format promises to run anywhere; the API may go from 1 to what
     * the device can make (nacre_renderer_create checks that limit). */
    {.key = "lightmap_size", .group = SCHEMA_TOP, .type = SCHEMA_INT, .field = "lightmap_size",
     .offset = TOP(lightmap_size), .lo = 16, .hi = 4096, .flags = SCHEMA_POW2 | SCHEMA_API_WIDER, .api_lo = 1,
     .def = {512}, .doc = "light-map texels per side"},
    {.key = "taps", .group = SCHEMA_TOP, .type = SCHEMA_INT, .field = "taps", .offset = TOP(taps),
     .ints = taps_allowed, .int_count = COUNT(taps_allowed), .def = {12},
     .doc = "Poisson-disc taps in addition to the centre sample"},
    {.key = "units", .group = SCHEMA_TOP, .type = SCHEMA_UNITS, .field = "units", .offset = TOP(units),
     .names = unit_names, .metres = unit_metres, .name_count = COUNT(unit_names), .def = {2},
     .doc = "unit of every length (see above)"},
    {.key = "ambient", .group = SCHEMA_TOP, .type = SCHEMA_GREY_RGB, .unit = SCHEMA_LINEAR, .field = "ambient", .offset = TOP(ambient),
     .lo = 0, .hi = 1000, .def = {0.03, 0.03, 0.03},
     .doc = "constant ambient light; a number means grey"},
    {.key = "specular", .group = SCHEMA_TOP, .type = SCHEMA_OBJECT, .field = "specular",
     .doc = "Blinn-Phong highlight on the outer surface"},
    {.key = "view_falloff", .group = SCHEMA_TOP, .type = SCHEMA_NUMBER, .unit = SCHEMA_LENGTH, .field = "view_falloff_m",
     .offset = TOP(view_falloff_m), .lo = 0, .hi = 1e6, .def = {0},
     .doc = "depth over which view attenuation reaches N·V; 0 means the material's total depth"},
    {.key = "interlayer_shadowing", .group = SCHEMA_TOP, .type = SCHEMA_BOOL, .field = "interlayer_shadowing",
     .offset = TOP(interlayer_shadowing), .def = {1},
     .doc = "light reaching a layer is multiplied by (1 - opacity) of the layers above it, per tap"},
    {.key = "interreflection", .group = SCHEMA_TOP, .type = SCHEMA_BOOL, .field = "interreflection",
     .offset = TOP(interreflection), .def = {0},
     .doc = "light bouncing between layers (reflected up by a layer, down again by those above) adds to "
            "the composite; off, each layer scatters once, as in the talk"},
    {.key = "blur_per_depth", .group = SCHEMA_TOP, .type = SCHEMA_GREY_RGB, .field = "blur_per_depth",
     .offset = TOP(blur_per_depth), .lo = 0, .hi = 1000, .def = {1, 1, 1},
     .doc = "light-map blur radius per unit of depth (a ratio, so unit-free); layer k's radius is "
            "`blur_per_depth * blur_k * depth_k`; `[r, g, b]` gives each channel its own, a number "
            "all three"},
    {.key = "blur_law", .group = SCHEMA_TOP, .type = SCHEMA_ENUM, .field = "blur_law", .offset = TOP(blur_law),
     .names = blur_law_names, .name_count = NACRE_BLUR_LAW_COUNT, .def = {NACRE_BLUR_LAW_GAP},
     .doc = "how the light blur adds up over several gaps: `\"gap\"`, the talk's, blurs each gap by its own "
            "radius, so slicing a gap into n shrinks its blur to 1/sqrt(n); `\"depth\"` makes the light at depth "
            "z spread `blur_per_depth * z` (times the layers' `blur`) however the stack is sliced"},
    {.key = "propagation", .group = SCHEMA_TOP, .type = SCHEMA_ENUM, .field = "propagation",
     .offset = TOP(propagation), .names = propagation_names, .name_count = NACRE_PROPAGATION_COUNT,
     .def = {NACRE_PROPAGATION_DISC},
     .doc = "the light maps' blur per step (light-map lighting): `\"disc\"`, the talk's Poisson disc of the radius; "
            "`\"gaussian\"`, a separable Gaussian of the same variance (sigma = radius / 2 per axis) in two 1D "
            "passes, at most `taps` + 1 reads each; `\"pyramid\"`, the same Gaussian read from a prefiltered "
            "pyramid of the shadowed light map at the level of its variance, a few reads whatever the radius"},
    {.key = "base_blur", .group = SCHEMA_TOP, .type = SCHEMA_ENUM, .field = "base_blur",
     .offset = TOP(base_blur), .names = base_blur_names, .name_count = NACRE_BASE_BLUR_COUNT,
     .def = {NACRE_BASE_BLUR_TAPS},
     .doc = "how the inner layers' base and opacity maps are blurred: `\"taps\"`, the talk's Poisson disc of "
            "`taps` reads; `\"pyramid\"`, a Gaussian of the same variance (sigma = radius / 2 per axis) read "
            "at the matching level of a Gaussian pyramid built when the material loads: four trilinear reads "
            "per channel whatever the radius"},
    {.key = "ior", .group = SCHEMA_TOP, .type = SCHEMA_NUMBER, .field = "ior", .offset = TOP(ior), .lo = 1, .hi = 3,
     .flags = SCHEMA_OR_ZERO, .def = {0},
     .doc = "index of refraction of a smooth interface just above layer 0: the view refracts through the "
            "outer normal into the stack (docs/technique.md, section 3); 0 keeps the talk's mirrored "
            "transmission vector"},
    {.key = "fresnel", .group = SCHEMA_TOP, .type = SCHEMA_BOOL, .field = "fresnel", .offset = TOP(fresnel),
     .def = {0}, .needs = "ior",
     .doc = "dielectric Fresnel at that interface: the specular times F(V·H), the layers' light times "
            "(1 - F(N·L)) (1 - F(N·V))"},
    {.key = "layers", .group = SCHEMA_TOP, .type = SCHEMA_LAYERS, .field = "layer_count",
     .offset = TOP(layer_count), .lo = 1, .hi = NACRE_MAX_LAYERS, .flags = SCHEMA_REQUIRED,
     .doc = "the stack, outer surface first"},

    {.key = "strength", .group = SCHEMA_SPECULAR, .type = SCHEMA_NUMBER, .field = "specular_strength",
     .offset = TOP(specular_strength), .lo = 0, .hi = 1000, .def = {0},
     .doc = "the highlight's strength; 0 leaves the specular term out"},
    {.key = "power", .group = SCHEMA_SPECULAR, .type = SCHEMA_NUMBER, .field = "specular_power",
     .offset = TOP(specular_power), .lo = 1, .hi = 10000, .def = {64}, .doc = "the Blinn-Phong exponent"},

    {.key = "name", .group = SCHEMA_LAYER, .type = SCHEMA_STRING, .field = "name", .offset = LAYER(name),
     .default_doc = "none", .doc = "shown in summaries"},
    {.key = "base", .group = SCHEMA_LAYER, .type = SCHEMA_COLOUR_MAP, .unit = SCHEMA_SRGB, .field = "base_color",
     .offset = LAYER(base_color), .lo = 0, .hi = 1, .def = {0.8, 0.8, 0.8},
     .doc = "the layer's colour: an sRGB colour map, or a constant"},
    {.key = "opacity", .group = SCHEMA_LAYER, .type = SCHEMA_OPACITY, .field = "opacity", .offset = LAYER(opacity),
     .lo = 0, .hi = 1, .def = {1},
     .doc = "how much the layer hides what is below it: a constant; a map (linear, red channel); or the alpha "
            "channel of this layer's base map"},
    {.key = "opacity_scale", .group = SCHEMA_LAYER, .type = SCHEMA_SCALE, .field = "opacity",
     .offset = LAYER(opacity), .lo = 0, .hi = 1, .def = {1},
     .doc = "multiplies an opacity map or `\"base.a\"`; only allowed with those (stored in the `opacity` "
            "field)"},
    {.key = "normal", .group = SCHEMA_LAYER, .type = SCHEMA_TEXTURE, .field = "normal_path",
     .offset = LAYER(normal_path), .default_doc = "none (flat)", .doc = "tangent-space normal map, linear"},
    {.key = "normal_strength", .group = SCHEMA_LAYER, .type = SCHEMA_NUMBER, .field = "normal_strength",
     .offset = LAYER(normal_strength), .lo = 0, .hi = 10, .def = {1}, .doc = "scales the normal map's xy"},
    {.key = "depth", .group = SCHEMA_LAYER, .type = SCHEMA_NUMBER, .unit = SCHEMA_LENGTH, .field = "depth_m", .offset = LAYER(depth_m),
     .lo = 0, .hi = 1e6, .flags = SCHEMA_ZERO_ON_LAYER0, .def = {0}, .doc = "distance below the layer above"},
    {.key = "tint", .group = SCHEMA_LAYER, .type = SCHEMA_RGB, .unit = SCHEMA_SRGB, .field = "tint", .offset = LAYER(tint), .lo = 0,
     .hi = 1, .def = {1, 1, 1}, .doc = "multiplies light passing through the layer"},
    {.key = "blur", .group = SCHEMA_LAYER, .type = SCHEMA_GREY_RGB, .field = "blur", .offset = LAYER(blur),
     .lo = 0, .hi = 1000, .def = {1, 1, 1},
     .doc = "the layer's blur scale, of its light and its base; `[r, g, b]` per channel, a number all three"},
};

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
    default: return (float)v;
    }
}

double schema_to_file(const schema_key *k, double stored, double metres)
{
    switch (k->unit) {
    case SCHEMA_SRGB: return nacre_srgb_encode(stored);
    case SCHEMA_LENGTH: return stored / metres;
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
