/* Material files out: a nacre_material as JSON in the format of docs/materials.md, written
 * atomically. Every number is the shortest decimal that the parser reads back to the same float
 * (through its sRGB decode or unit conversion), so save -> load reproduces the edit exactly. */
/* realpath() is XSI. */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "view.h"

typedef struct sbuf {
    char *p;
    size_t len, cap;
    bool oom;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    if (b->oom) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(b->p ? b->p + b->len : NULL, b->p ? b->cap - b->len : 0, fmt, ap);
        va_end(ap);
        if (n < 0) { b->oom = true; return; }
        if (b->p && b->len + (size_t)n < b->cap) { b->len += (size_t)n; return; }
        size_t cap = (b->cap ? b->cap * 2 : 4096) + (size_t)n;
        char *q = realloc(b->p, cap);
        if (!q) { b->oom = true; return; }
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

/* ---- numbers that read back exactly ------------------------------------------------------ */
typedef float (*decode_fn)(double v, double k);

static float dec_plain(double v, double k) { (void)k; return (float)v; }
static float dec_length(double v, double metres) { return (float)(v * metres); }
/* The parser's own sRGB decode (material.c). */
static float dec_srgb(double c, double k)
{
    (void)k;
    return (float)(c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4));
}
static double enc_srgb(double l) { return l <= 0.0031308 ? l * 12.92 : 1.055 * pow(l, 1.0 / 2.4) - 0.055; }

/* Plain decimals where they are short (60, not 6e+01); exponents only for the very small or
 * large. */
static void plain_decimal(char *buf, size_t n)
{
    if (!strchr(buf, 'e')) return;
    double v = strtod(buf, NULL);
    if (!(fabs(v) >= 1e-6 && fabs(v) < 1e15)) return;
    char alt[64];
    for (int d = 0; d <= 24; ++d) {
        snprintf(alt, sizeof alt, "%.*f", d, v);
        if (strtod(alt, NULL) == v) {
            snprintf(buf, n, "%s", alt);
            return;
        }
    }
}

static void sb_number(sbuf *b, double approx, float want, double lo, double hi, decode_fn dec, double k)
{
    char buf[64];
    if (!isfinite(approx)) approx = lo;
    approx = approx < lo ? lo : approx > hi ? hi : approx;
    for (int prec = 1; prec <= 17; ++prec) {
        snprintf(buf, sizeof buf, "%.*g", prec, approx);
        double v = strtod(buf, NULL);
        if (v >= lo && v <= hi && dec(v, k) == want) {
            plain_decimal(buf, sizeof buf);
            sb_printf(b, "%s", buf);
            return;
        }
    }
    snprintf(buf, sizeof buf, "%.17g", approx);
    sb_printf(b, "%s", buf);
}

static void sb_plain(sbuf *b, float v, double lo, double hi) { sb_number(b, v, v, lo, hi, dec_plain, 0); }

static void sb_rgb(sbuf *b, const float c[3], bool srgb, double hi)
{
    sb_printf(b, "[");
    for (int i = 0; i < 3; ++i) {
        if (i) sb_printf(b, ", ");
        if (srgb) sb_number(b, enc_srgb(c[i]), c[i], 0, 1, dec_srgb, 0);
        else sb_plain(b, c[i], 0, hi);
    }
    sb_printf(b, "]");
}

static double unit_metres(const char *units)
{
    static const struct { const char *name; double metres; } table[] = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"um", 1e-6}};
    for (size_t i = 0; i < sizeof table / sizeof table[0]; ++i)
        if (units && !strcmp(units, table[i].name)) return table[i].metres;
    return 0.001;
}

static void sb_length(sbuf *b, float metres_value, double metres_per_unit)
{
    sb_number(b, metres_value / metres_per_unit, metres_value, 0, 1e6, dec_length, metres_per_unit);
}

/* ---- paths ------------------------------------------------------------------------------- */
char *view_dirname(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash) return strdup(".");
    if (slash == path) return strdup("/");
    size_t n = (size_t)(slash - path);
    char *d = malloc(n + 1);
    if (d) memcpy(d, path, n), d[n] = '\0';
    return d;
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

char *view_relative_path(const char *path, const char *dir)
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
    if (strcmp(d, "/") == 0) common = 0;
    else if (common == 0) { /* only the root in common: an absolute path reads better than ../../.. */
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
    char *rel = dir ? view_relative_path(path, dir) : strdup(path);
    if (!rel) { b->oom = true; return; }
    /* "base.a" alone means the base map's alpha; a file of that name needs "./". */
    if (!strcmp(rel, "base.a")) sb_string(b, "./base.a");
    else sb_string(b, rel);
    free(rel);
}

/* ---- the file ------------------------------------------------------------------------------ */
char *view_material_to_json(const nacre_material *m, const char *dir, const char *comment)
{
    sbuf b = {0};
    double unit = unit_metres(m->units);
    if (comment) {
        sb_printf(&b, "// ");
        for (const char *c = comment; *c; ++c) sb_printf(&b, "%c", (unsigned char)*c < 0x20 ? ' ' : *c);
        sb_printf(&b, "\n");
    }
    sb_printf(&b, "{\n    \"nacre\": 1,\n");
    if (m->name) sb_printf(&b, "    \"name\": "), sb_string(&b, m->name), sb_printf(&b, ",\n");
    sb_printf(&b, "    \"lighting\": \"%s\",\n", nacre_lighting_name(m->lighting));
    sb_printf(&b, "    \"lightmap_size\": %d,\n    \"taps\": %d,\n", m->lightmap_size, m->taps);
    sb_printf(&b, "    \"units\": "), sb_string(&b, m->units ? m->units : "mm"), sb_printf(&b, ",\n");
    sb_printf(&b, "    \"ambient\": "), sb_rgb(&b, m->ambient, false, 1000), sb_printf(&b, ",\n");
    sb_printf(&b, "    \"specular\": {\"strength\": "), sb_plain(&b, m->specular_strength, 0, 1000);
    sb_printf(&b, ", \"power\": "), sb_plain(&b, m->specular_power, 1, 10000), sb_printf(&b, "},\n");
    sb_printf(&b, "    \"view_falloff\": "), sb_length(&b, m->view_falloff_m, unit), sb_printf(&b, ",\n");
    sb_printf(&b, "    \"interlayer_shadowing\": %s,\n", m->interlayer_shadowing ? "true" : "false");
    sb_printf(&b, "    \"blur_per_depth\": "), sb_plain(&b, m->blur_per_depth, 0, 1000), sb_printf(&b, ",\n");
    sb_printf(&b, "    \"layers\": [");
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        sb_printf(&b, "%s\n        {\n", k ? "," : "");
        if (l->name) sb_printf(&b, "            \"name\": "), sb_string(&b, l->name), sb_printf(&b, ",\n");
        sb_printf(&b, "            \"base\": ");
        if (l->base_source == NACRE_SOURCE_MAP && l->base_path) sb_path(&b, l->base_path, dir);
        else sb_rgb(&b, l->base_color, true, 1);
        sb_printf(&b, ",\n            \"opacity\": ");
        bool scaled = false;
        if (l->opacity_source == NACRE_SOURCE_BASE_ALPHA) sb_string(&b, "base.a"), scaled = true;
        else if (l->opacity_source == NACRE_SOURCE_MAP && l->opacity_path) sb_path(&b, l->opacity_path, dir), scaled = true;
        else sb_plain(&b, l->opacity, 0, 1);
        if (scaled) sb_printf(&b, ",\n            \"opacity_scale\": "), sb_plain(&b, l->opacity, 0, 1);
        if (l->normal_path) {
            sb_printf(&b, ",\n            \"normal\": "), sb_path(&b, l->normal_path, dir);
            sb_printf(&b, ",\n            \"normal_strength\": "), sb_plain(&b, l->normal_strength, 0, 10);
        }
        sb_printf(&b, ",\n            \"depth\": ");
        if (k == 0) sb_printf(&b, "0");
        else sb_length(&b, l->depth_m, unit);
        sb_printf(&b, ",\n            \"tint\": "), sb_rgb(&b, l->tint, true, 1);
        sb_printf(&b, ",\n            \"blur\": "), sb_plain(&b, l->blur, 0, 1000);
        sb_printf(&b, "\n        }");
    }
    sb_printf(&b, "\n    ]\n}\n");
    if (b.oom) {
        free(b.p);
        return NULL;
    }
    return b.p;
}

static nacre_result fail(nacre_error *err, nacre_result code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static nacre_result fail(nacre_error *err, nacre_result code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->code = code;
    }
    return code;
}

nacre_result view_material_save(const nacre_material *m, const char *path, nacre_error *err)
{
    char *dir = view_dirname(path);
    char comment[1200];
    snprintf(comment, sizeof comment, "%s - written by nacre view%s%s", path, m->path ? " from " : "",
             m->path ? m->path : "");
    char *json = dir ? view_material_to_json(m, dir, comment) : NULL;
    if (!json) {
        free(dir);
        return fail(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", path);
    }
    /* Only what the parser accepts is written (a panel edit may name a missing texture). */
    nacre_material *check = NULL;
    nacre_error perr = {0};
    nacre_result pr = nacre_material_parse(json, strlen(json), path, dir, &check, &perr);
    nacre_material_destroy(check);
    free(dir);
    if (pr != NACRE_OK) {
        free(json);
        return fail(err, pr, "%s: not saved, the material is not valid: %s", path, perr.message);
    }
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.%ld.tmp", path, (long)getpid());
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        int e = errno;
        free(json);
        return fail(err, NACRE_ERROR_IO, "%s: cannot write: %s", path, strerror(e));
    }
    size_t n = strlen(json);
    bool ok = fwrite(json, 1, n, f) == n;
    ok = fflush(f) == 0 && ok;
    ok = fsync(fileno(f)) == 0 && ok;
    int e = errno;
    ok = fclose(f) == 0 && ok;
    free(json);
    if (!ok || rename(tmp, path) != 0) {
        if (ok) e = errno;
        unlink(tmp);
        return fail(err, NACRE_ERROR_IO, "%s: cannot write: %s", path, strerror(e));
    }
    return NACRE_OK;
}

nacre_result view_material_copy(const nacre_material *m, const char *dir, const char *name, nacre_material **out,
                                nacre_error *err)
{
    *out = NULL;
    char *json = view_material_to_json(m, dir, NULL);
    if (!json) return fail(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    nacre_result r = nacre_material_parse(json, strlen(json), name, dir, out, err);
    free(json);
    if (r == NACRE_OK && m->path && !((*out)->path = strdup(m->path))) {
        nacre_material_destroy(*out);
        *out = NULL;
        return fail(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    }
    return r;
}
