/* material_write.c - material files out: a nacre_material as the text of docs/materials.md,
 * key by key from the key table (material_schema.h). Every number is the shortest decimal that
 * the parser reads back to the same float through the key's own conversion (sRGB decode, unit),
 * so save -> load reproduces the material exactly. Only a material that validates is written,
 * and only when the parser reads the text back equal to it; files are replaced atomically. */
#define _XOPEN_SOURCE 700 /* realpath */

#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
#include "material_schema.h"
#include "nacre/util.h"

/* ---------------------------------------------------------------- a growing text */

typedef struct sbuf {
    char *p;
    size_t len, cap;
    bool oom;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) NACRE_PRINTF(2, 3);
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    if (b->oom) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(b->p ? b->p + b->len : NULL, b->p ? b->cap - b->len : 0, fmt, ap);
        va_end(ap);
        if (n < 0) {
            b->oom = true;
            return;
        }
        if (b->p && b->len + (size_t)n < b->cap) {
            b->len += (size_t)n;
            return;
        }
        size_t cap = (b->cap ? b->cap * 2 : 4096) + (size_t)n;
        char *q = realloc(b->p, cap);
        if (!q) {
            b->oom = true;
            return;
        }
        b->p = q, b->cap = cap;
    }
}

static void sb_string(sbuf *b, const char *s)
{
    sb_printf(b, "\"");
    for (const unsigned char *c = (const unsigned char *)s; *c; ++c) {
        if (*c == '"' || *c == '\\') sb_printf(b, "\\%c", *c);
        else if (*c < 0x20) sb_printf(b, "\\u%04x", *c);
        else sb_printf(b, "%c", *c);
    }
    sb_printf(b, "\"");
}

/* ---------------------------------------------------------------- numbers that read back */

/* v printed with fmt and precision; returns what strtod reads back. The C locale's decimal
 * point is used both ways, then written as the '.' JSON wants. */
static double print_number(char *buf, size_t n, const char *fmt, int prec, double v)
{
    snprintf(buf, n, fmt, prec, v);
    double back = strtod(buf, NULL);
    const char *dp = localeconv()->decimal_point;
    if (dp && dp[0] && dp[0] != '.' && !dp[1])
        for (char *c = buf; *c; ++c)
            if (*c == dp[0]) *c = '.';
    return back;
}

/* Plain decimals where they are short (60, not 6e+01); exponents only for the very small or
 * large. */
static void plain_decimal(char *buf, size_t n, double v)
{
    if (!strchr(buf, 'e') || !(fabs(v) >= 1e-6 && fabs(v) < 1e15)) return;
    char alt[64];
    for (int d = 0; d <= 24; ++d) {
        if (print_number(alt, sizeof alt, "%.*f", d, v) == v) {
            snprintf(buf, n, "%s", alt);
            return;
        }
    }
}

/* The stored float `want` of key k as its shortest file decimal within the key's range. */
static void sb_number(sbuf *b, const schema_key *k, float want, double metres)
{
    if ((k->flags & SCHEMA_OR_ZERO) && want == 0) { /* "off", outside [lo, hi] by design */
        sb_printf(b, "0");
        return;
    }
    double approx = schema_to_file(k, want, metres);
    approx = approx < k->lo ? k->lo : approx > k->hi ? k->hi : approx;
    char buf[64];
    for (int prec = 1; prec <= 17; ++prec) {
        double v = print_number(buf, sizeof buf, "%.*g", prec, approx);
        if (v >= k->lo && v <= k->hi && schema_to_stored(k, v, metres) == want) {
            plain_decimal(buf, sizeof buf, v);
            sb_printf(b, "%s", buf);
            return;
        }
    }
    print_number(buf, sizeof buf, "%.*g", 17, approx);
    sb_printf(b, "%s", buf);
}

static void sb_rgb(sbuf *b, const schema_key *k, const float c[3], double metres)
{
    sb_printf(b, "[");
    for (int i = 0; i < 3; ++i) {
        if (i) sb_printf(b, ", ");
        sb_number(b, k, c[i], metres);
    }
    sb_printf(b, "]");
}

/* ---------------------------------------------------------------- paths */

char *nacre_material_dir(const char *path)
{
    const char *slash = path ? strrchr(path, '/') : NULL;
    if (!slash) return strdup(".");
    if (slash == path) return strdup("/");
    return strndup(path, (size_t)(slash - path));
}

static char *absolute(const char *path)
{
    char *r = realpath(path, NULL);
    if (r || path[0] == '/') return r ? r : strdup(path);
    char cwd[4096];
    if (!getcwd(cwd, sizeof cwd)) return strdup(path);
    size_t n = strlen(cwd) + strlen(path) + 2;
    char *a = malloc(n);
    if (a) snprintf(a, n, "%s/%s", cwd, path);
    return a;
}

char *nacre_material_relative_path(const char *path, const char *dir)
{
    char *p = absolute(path), *d = realpath(dir, NULL);
    if (!p || !d || p[0] != '/') {
        free(d);
        return p ? p : strdup(path);
    }
    /* Longest common run of whole components. */
    size_t common = 0, i = 0;
    for (;; ++i) {
        char a = p[i], c = d[i];
        if ((a == '/' || a == '\0') && (c == '/' || c == '\0')) common = i;
        if (a != c || a == '\0') break;
    }
    if (strcmp(d, "/") == 0) {
        common = 0;
    } else if (common == 0) { /* only the root in common: an absolute path reads better than ../../.. */
        free(d);
        return p;
    }
    int ups = 0;
    for (const char *q = d + common; *q; ++q)
        if (*q == '/' && q[1]) ups++;
    const char *rest = p + common + (p[common] == '/');
    size_t n = (size_t)ups * 3 + strlen(rest) + 3;
    char *r = malloc(n);
    if (r) {
        r[0] = '\0';
        for (int k = 0; k < ups; ++k) strcat(r, "../");
        strcat(r, rest);
    }
    free(p);
    free(d);
    return r;
}

static void sb_path(sbuf *b, const char *path, const char *dir)
{
    /* A glTF map's name is not a file: written as it is. */
    char *rel = dir && !nacre_material_path_is_gltf(path) ? nacre_material_relative_path(path, dir) : strdup(path);
    if (!rel) {
        b->oom = true;
        return;
    }
    /* "base.a" alone means the base map's alpha; a file of that name needs "./". */
    sb_string(b, strcmp(rel, "base.a") ? rel : "./base.a");
    free(rel);
}

/* ---------------------------------------------------------------- the text */

typedef struct writer {
    sbuf b;
    const nacre_material *m;
    const char *dir;
    double metres;
} writer;

static void put_group(writer *w, schema_group g, const void *base, const char *sep);

/* Whether key k is written for this base: absent strings and maps are left out, and so is an
 * opacity scale without an opacity map (the parser refuses one there). A setting that is off
 * (0 for SCHEMA_OR_ZERO, false for a bool that needs another key) is left out too, so a
 * material without it saves as it did before the setting existed. */
static bool present(const schema_key *k, const void *base, double metres)
{
    const nacre_layer *L = base;
    if (k->type == SCHEMA_STRING || k->type == SCHEMA_TEXTURE) return *(char *const *)schema_field_c(k, base) != NULL;
    if (k->type == SCHEMA_SCALE) return L->opacity_source != NACRE_SOURCE_CONSTANT;
    if (k->flags & SCHEMA_OR_ZERO) return *(const float *)schema_field_c(k, base) != 0;
    if (k->needs) return *(const bool *)schema_field_c(k, base);
    if (k->flags & SCHEMA_OMIT_DEFAULT) {
        const void *f = schema_field_c(k, base);
        if (k->type == SCHEMA_ENUM) return *(const int *)f != (int)k->def[0];
        if (k->type == SCHEMA_BOOL) return *(const bool *)f != (k->def[0] != 0);
        const int n = k->type == SCHEMA_NUMBER ? 1 : 3;
        for (int c = 0; c < n; ++c)
            if (((const float *)f)[c] != schema_to_stored(k, k->def[c], metres)) return true;
        return false;
    }
    return true;
}

static void put_value(writer *w, const schema_key *k, const void *base)
{
    sbuf *b = &w->b;
    const void *f = schema_field_c(k, base);
    const nacre_layer *L = base;
    switch (k->type) {
    case SCHEMA_VERSION:
    case SCHEMA_INT: sb_printf(b, "%d", *(const int *)f); break;
    case SCHEMA_STRING:
    case SCHEMA_UNITS: sb_string(b, *(char *const *)f); break;
    case SCHEMA_ENUM: sb_string(b, k->names[*(const int *)f]); break;
    case SCHEMA_BOOL: sb_printf(b, "%s", *(const bool *)f ? "true" : "false"); break;
    case SCHEMA_NUMBER:
    case SCHEMA_SCALE: sb_number(b, k, *(const float *)f, w->metres); break;
    case SCHEMA_GREY_RGB: {
        const float *c = f; /* a number when the three are one: how the file format says "all three" */
        if (c[0] == c[1] && c[1] == c[2]) sb_number(b, k, c[0], w->metres);
        else sb_rgb(b, k, c, w->metres);
        break;
    }
    case SCHEMA_RGB: sb_rgb(b, k, f, w->metres); break;
    case SCHEMA_COLOUR_MAP:
        if (L->base_source == NACRE_SOURCE_MAP) sb_path(b, L->base_path, w->dir);
        else sb_rgb(b, k, f, w->metres);
        break;
    case SCHEMA_OPACITY:
        if (L->opacity_source == NACRE_SOURCE_BASE_ALPHA) sb_string(b, "base.a");
        else if (L->opacity_source == NACRE_SOURCE_MAP) sb_path(b, L->opacity_path, w->dir);
        else sb_number(b, k, *(const float *)f, w->metres);
        break;
    case SCHEMA_TEXTURE: sb_path(b, *(char *const *)f, w->dir); break;
    case SCHEMA_OBJECT:
        sb_printf(b, "{");
        put_group(w, SCHEMA_SPECULAR, base, ", ");
        sb_printf(b, "}");
        break;
    case SCHEMA_LAYERS:
        sb_printf(b, "[");
        for (int i = 0; i < w->m->layer_count; ++i) {
            sb_printf(b, "%s\n        {\n            ", i ? "," : "");
            put_group(w, SCHEMA_LAYER, &w->m->layers[i], ",\n            ");
            sb_printf(b, "\n        }");
        }
        sb_printf(b, "\n    ]");
        break;
    }
}

/* present() for the keys whose default depends on the format version (material_schema.h):
 * in format 2 "ior" is written unless it is 1.4 (0 too: no interface), "fresnel" unless it is
 * on exactly where there is an interface. */
static bool present_in(const writer *w, const schema_key *k, const void *base)
{
    if (w->m->version >= 2 && k->group == SCHEMA_TOP) {
        const nacre_material *m = base;
        if (!strcmp(k->key, "ior")) return m->ior != SCHEMA_V2_IOR;
        if (!strcmp(k->key, "fresnel")) return m->fresnel != (m->ior > 0);
    }
    return present(k, base, w->metres);
}

static void put_group(writer *w, schema_group g, const void *base, const char *sep)
{
    int n;
    const schema_key *k = schema_group_keys(g, &n);
    bool first = true;
    for (int i = 0; i < n; ++i) {
        if (!present_in(w, &k[i], base)) continue;
        sb_printf(&w->b, "%s\"%s\": ", first ? "" : sep, k[i].key);
        put_value(w, &k[i], base);
        first = false;
    }
}

/* The file text of a valid material; NULL when out of memory. */
static char *format(const nacre_material *m, const char *dir, const char *comment)
{
    writer w = {.m = m, .dir = dir, .metres = schema_unit_metres(schema_unit_index(m->units))};
    if (comment) {
        sb_printf(&w.b, "// ");
        for (const char *c = comment; *c; ++c) sb_printf(&w.b, "%c", (unsigned char)*c < 0x20 ? ' ' : *c);
        sb_printf(&w.b, "\n");
    }
    sb_printf(&w.b, "{\n    ");
    put_group(&w, SCHEMA_TOP, m, ",\n    ");
    sb_printf(&w.b, "\n}\n");
    if (w.b.oom) {
        free(w.b.p);
        return NULL;
    }
    return w.b.p;
}

/* ---------------------------------------------------------------- reading back equal */

static bool same_file(const char *a, const char *b)
{
    if (!a || !b) return a == b;
    struct stat sa, sb;
    if (stat(a, &sa) != 0 || stat(b, &sb) != 0) return !strcmp(a, b);
    return sa.st_ino == sb.st_ino && sa.st_dev == sb.st_dev;
}

/* The first key of group g whose value differs between a and b, or NULL. Texture paths are
 * compared as files (the text holds them relative to the new directory); a name left NULL
 * reads back as the file's default. */
static const schema_key *differs(const nacre_material *ma, const nacre_material *mb, schema_group g, const void *a,
                                 const void *b)
{
    int n;
    const schema_key *k = schema_group_keys(g, &n);
    const nacre_layer *la = a, *lb = b;
    for (int i = 0; i < n; ++i, ++k) {
        const void *fa = schema_field_c(k, a), *fb = schema_field_c(k, b);
        bool same = true;
        switch (k->type) {
        case SCHEMA_VERSION:
        case SCHEMA_INT: same = *(const int *)fa == *(const int *)fb; break;
        case SCHEMA_ENUM: same = *(const int *)fa == *(const int *)fb; break;
        case SCHEMA_BOOL: same = *(const bool *)fa == *(const bool *)fb; break;
        case SCHEMA_STRING: {
            const char *sa = *(char *const *)fa, *sb = *(char *const *)fb;
            same = sa ? sb && !strcmp(sa, sb) : g != SCHEMA_TOP ? !sb : true;
            break;
        }
        case SCHEMA_UNITS: same = !strcmp(ma->units, mb->units) && ma->unit_m == mb->unit_m; break;
        case SCHEMA_NUMBER:
        case SCHEMA_SCALE: same = *(const float *)fa == *(const float *)fb; break;
        case SCHEMA_GREY_RGB:
        case SCHEMA_RGB: same = !memcmp(fa, fb, 3 * sizeof(float)); break;
        case SCHEMA_COLOUR_MAP:
            same = la->base_source == lb->base_source &&
                   (la->base_source == NACRE_SOURCE_MAP ? same_file(la->base_path, lb->base_path)
                                                         : !memcmp(fa, fb, 3 * sizeof(float)));
            break;
        case SCHEMA_OPACITY:
            same = la->opacity_source == lb->opacity_source && la->opacity == lb->opacity &&
                   (la->opacity_source != NACRE_SOURCE_MAP || same_file(la->opacity_path, lb->opacity_path));
            break;
        case SCHEMA_TEXTURE: same = same_file(*(char *const *)fa, *(char *const *)fb); break;
        case SCHEMA_OBJECT: {
            const schema_key *d = differs(ma, mb, SCHEMA_SPECULAR, a, b);
            if (d) return d;
            break;
        }
        case SCHEMA_LAYERS:
            same = ma->layer_count == mb->layer_count;
            for (int l = 0; same && l < ma->layer_count; ++l) {
                const schema_key *d = differs(ma, mb, SCHEMA_LAYER, &ma->layers[l], &mb->layers[l]);
                if (d) return d;
            }
            break;
        }
        if (!same) return k;
    }
    return NULL;
}

/* Validates m, formats it for `dir` and parses the text back (messages naming `name`), which
 * must give m again. On success *text and *back are the caller's. */
static nacre_result format_checked(const nacre_material *m, const char *dir, const char *name, const char *comment,
                                   char **text, nacre_material **back, nacre_error *err)
{
    *text = NULL;
    *back = NULL;
    nacre_result r = nacre_material_validate(m, err);
    if (r) return r;
    if (!(*text = format(m, dir, comment))) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", name);
    r = nacre_material_parse(*text, strlen(*text), name, dir, back, err);
    const schema_key *k = r ? NULL : differs(m, *back, SCHEMA_TOP, m, *back);
    if (k) {
        nacre_material_destroy(*back);
        *back = NULL;
        const char *noun = schema_group_noun(k->group);
        r = NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                      "%s: the text would not read back as the material (%s%s%s differs)", name, noun,
                      *noun ? " " : "", k->key);
    }
    if (r) {
        free(*text);
        *text = NULL;
    }
    return r;
}

/* ---------------------------------------------------------------- the calls */

nacre_result nacre_material_write(const nacre_material *m, const char *path, nacre_error *err)
{
    if (!m || !path || !*path)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_write needs a material and a path");
    char *dir = nacre_material_dir(path);
    if (!dir) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", path);
    char comment[1200];
    snprintf(comment, sizeof comment, "%s - written by nacre%s%s", path, m->path ? " from " : "",
             m->path ? m->path : "");
    char *text = NULL;
    nacre_material *back = NULL;
    nacre_error why = {0};
    nacre_result r = format_checked(m, dir, path, comment, &text, &back, &why);
    free(dir);
    nacre_material_destroy(back);
    if (r) return NACRE_ERR(err, r, "%s: not saved, the material is not valid: %s", path, why.message);

    nacre_atomic_file a;
    char msg[1024];
    bool ok = nacre_atomic_open(&a, path, msg, sizeof msg);
    if (ok) {
        fputs(text, a.f); /* a short write sets the stream's error, which commit reports */
        ok = nacre_atomic_commit(&a, msg, sizeof msg);
    }
    free(text);
    return ok ? NACRE_OK : NACRE_ERR(err, NACRE_ERROR_IO, "%s", msg);
}

nacre_result nacre_material_copy(const nacre_material *m, const char *dir, const char *name, nacre_material **out,
                                 nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_copy: out is NULL");
    *out = NULL;
    if (!m) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_copy: the material is NULL");
    const char *what = name ? name : "<copy>";
    char *text = NULL;
    nacre_result r = format_checked(m, dir, what, NULL, &text, out, err);
    free(text);
    if (r == NACRE_OK && m->path && !((*out)->path = strdup(m->path))) {
        nacre_material_destroy(*out);
        *out = NULL;
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", what);
    }
    return r;
}
