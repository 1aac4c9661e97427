/* material_schema.h - internal: the one table of material keys.
 *
 * Every key a material file may hold (docs/materials.md) is one row of nacre/material_keys.def:
 * its group (the top-level object, the "specular" object, a layer), its type, the range of its
 * file value, its default, the struct member that stores it, its GPU slot, its viewer widget,
 * its summary and a one-line doc. The table drives the parser
 * (material_read.c: which keys exist, their types and ranges), the defaults
 * (nacre_material_create_default and the parser), nacre_material_validate
 * (material_validate.c), the summary's values and the writer (material_write.c); the docs'
 * key tables are checked against it (tests/test_material_docs.c). Read-only; tests walk it.
 *
 * Values are in the file's space here: colours sRGB-encoded, lengths in the file's unit. The
 * stored space (linear colours, metres) is one conversion away: schema_to_stored and
 * schema_to_file.
 */
#ifndef NACRE_MATERIAL_SCHEMA_H
#define NACRE_MATERIAL_SCHEMA_H

#include <stdbool.h>
#include <stddef.h>

#include "nacre/material.h"

/* The format versions this build reads: 1 and 2. Version 2 differs in two defaults only, decided
 * by docs/physics.md section 13.4: an interface of index SCHEMA_V2_IOR over the stack ("ior"),
 * with "fresnel" on wherever there is an interface. A version-1 file reads as it always has
 * (no interface), and a material made in code is version 1 with the struct's own defaults. */
#define SCHEMA_FORMAT_VERSION_MIN 1
#define SCHEMA_FORMAT_VERSION 2
#define SCHEMA_V2_IOR 1.4f

typedef enum schema_group {
    SCHEMA_TOP,      /* the top-level object; stored in nacre_material */
    SCHEMA_SPECULAR, /* the "specular" object; stored in nacre_material */
    SCHEMA_LAYER,    /* a layer object; stored in nacre_layer */
    SCHEMA_GROUP_COUNT
} schema_group;

/* The shape of a key's value in the file and, after the comment's ';', how it is stored. */
typedef enum schema_type {
    SCHEMA_VERSION,    /* integer equal to lo, checked before any other key; int */
    SCHEMA_INT,        /* integer: one of `ints`, or in [lo, hi] (a power of two with POW2); int */
    SCHEMA_NUMBER,     /* number in [lo, hi]; float */
    SCHEMA_STRING,     /* any string; char * (NULL when absent) */
    SCHEMA_ENUM,       /* one of `names`; an enum (stored as its index) */
    SCHEMA_UNITS,      /* one of `names`; char * and unit_m (`metres` per unit) */
    SCHEMA_BOOL,       /* true or false; bool */
    SCHEMA_GREY_RGB,   /* a number (grey) or [r, g, b], each in [lo, hi]; float[3] */
    SCHEMA_RGB,        /* [r, g, b], each in [lo, hi]; float[3] */
    SCHEMA_COLOUR_MAP, /* a texture path or [r, g, b]; base_source/base_color/base_path */
    SCHEMA_OPACITY,    /* a number in [lo, hi], a texture path or "base.a"; opacity_source/opacity/
                        * opacity_path */
    SCHEMA_SCALE,      /* number in [lo, hi] scaling an opacity map or "base.a"; the opacity float */
    SCHEMA_TEXTURE,    /* a texture path; char * (NULL when absent) and normal_loc */
    SCHEMA_OBJECT,     /* an object of SCHEMA_SPECULAR keys, or a number: that group's first key */
    SCHEMA_LAYERS      /* an array of lo..hi layer objects; layer_count and layers[] */
} schema_type;

/* What a number (or each colour component) is in the file, and so how it is stored. */
typedef enum schema_unit {
    SCHEMA_PLAIN,  /* stored as it is */
    SCHEMA_LENGTH, /* in the file's "units"; stored in metres */
    SCHEMA_PER_LENGTH, /* per file unit (a coefficient such as an absorption); stored per metre */
    SCHEMA_SRGB,   /* an sRGB-encoded colour; stored linear (nacre_srgb_decode) */
    SCHEMA_LINEAR  /* a linear colour or light; stored as it is */
} schema_unit;

enum {
    SCHEMA_REQUIRED = 1u << 0,       /* the object must have it */
    SCHEMA_POW2 = 1u << 1,           /* an integer that must be a power of two */
    SCHEMA_ZERO_ON_LAYER0 = 1u << 2, /* a layer length that must be 0 on layer 0 */
    SCHEMA_API_WIDER = 1u << 3,      /* the API accepts api_lo up to the device's limit */
    SCHEMA_OR_ZERO = 1u << 4,        /* a number that may also be 0 (the setting off) */
    SCHEMA_OMIT_DEFAULT = 1u << 5    /* written only when not the default, so a material without it
                                      * saves as it did before the key existed */
};

/* A layer key's part of its layer's summary line (nacre_material_summary). */
typedef enum schema_summary {
    SCHEMA_S_NONE,   /* not on its own: the layer's label (name), or another key's part */
    SCHEMA_S_ALWAYS, /* "  key VALUE" */
    SCHEMA_S_SET,    /* the same, only when it is not the default (a map: when it has one) */
    SCHEMA_S_TOTAL,  /* "  key VALUE (total SUM)": a length with the sum down to this layer */
    SCHEMA_S_TIMES   /* " xVALUE" after the key before it, when that one is shown */
} schema_summary;

/* Whether a layer number reaches the shaders (a GpuLayer slot, shaders/shared.h). */
typedef enum schema_gpu { SCHEMA_NO_GPU, SCHEMA_GPU } schema_gpu;

typedef struct schema_key {
    const char *key;   /* as in the file */
    schema_group group;
    schema_type type;
    schema_unit unit;
    const char *field; /* the struct member, as API messages name it */
    size_t offset;     /* of that member in nacre_material (top, specular) or nacre_layer */
    double lo, hi;     /* the file's range: the value, or each colour component */
    unsigned flags;
    double api_lo;     /* with SCHEMA_API_WIDER: the API's lowest value */
    const int *ints;   /* SCHEMA_INT: the allowed values, if a list */
    int int_count;
    const char *const *names; /* SCHEMA_ENUM, SCHEMA_UNITS: the allowed strings */
    const double *metres;     /* SCHEMA_UNITS: metres per unit, by name */
    int name_count;
    double def[3];     /* the default, file space; for names, the index */
    const char *default_doc; /* the docs' default when it is not a value (strings, textures) */
    const char *doc;   /* what it means: the docs' last column */
    const char *needs; /* SCHEMA_BOOL: true needs this key of the same group to be nonzero */
    schema_summary summary; /* LAYER keys: their part of the summary line */
    schema_gpu gpu;    /* LAYER numbers: in GpuLayer under the field's name */
} schema_key;

/* The whole table, groups in order (top, specular, layer), each in the docs' order. */
const schema_key *schema_keys(int *count);
/* The keys of one group: a contiguous run of the table (at most JSON_MAX_KEYS). */
const schema_key *schema_group_keys(schema_group g, int *count);
/* The key named `name` in group g, or NULL. */
const schema_key *schema_find(schema_group g, const char *name);
/* "specular" for the specular group, "layer" for layers, "" at the top. */
const char *schema_group_noun(schema_group g);

/* The default unit (index into the units key's names) and its metres per unit. */
int schema_default_unit(void);
/* The units index of `units`, or -1. */
int schema_unit_index(const char *units);
double schema_unit_metres(int unit);

/* A file value of k (a component, for colours) as stored, given the file's metres per unit: the
 * conversion k->unit names. */
float schema_to_stored(const schema_key *k, double file_value, double metres);
/* A stored value back in the file's space (sRGB, file units), in double precision. */
double schema_to_file(const schema_key *k, double stored, double metres);

/* The member k stores, in base (a nacre_material for top and specular keys, else a layer). */
void *schema_field(const schema_key *k, void *base);
const void *schema_field_c(const schema_key *k, const void *base);

/* Every default of the group, into base (strings stay as they are). */
void schema_defaults(schema_group g, void *base);

/* The allowed choices of a names or ints key, as messages list them: 1, 4, 8 or "m", "cm"
 * (quote: the quote character around names, "" for none). */
void schema_choices(const schema_key *k, const char *quote, char *buf, size_t len);

/* The parser's walk (material_read.c): the tokens of a checked document into m, which holds the
 * defaults. Errors at their place in the file. */
struct json_doc;
nacre_result material_read(struct json_doc *d, const char *base_dir, nacre_material *m);

#endif
