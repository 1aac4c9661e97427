/* material.c - material files: read, blank comments, check the JSON, walk the schema.
 *
 * The steps, each pinning its errors to a byte of the file:
 *   1. read (regular files only, at most 16 MiB);
 *   2. blank comments to spaces, keeping every byte offset and newline;
 *   3. a strict, iterative JSON syntax check. jsmn alone accepts missing commas and colons and
 *      bare words, and its search for the bracket a ']' closes walks up the open containers, so
 *      nesting is capped (the schema itself never goes deeper than 4 levels);
 *   4. jsmn tokens: count, allocate, parse;
 *   5. a walker that only descends where the schema allows. Lengths are kept in file units until
 *      the whole top-level object is read, since "units" may come after "layers".
 * The format is documented in docs/materials.md; keep the two in step.
 */
#define _POSIX_C_SOURCE 200809L

#include "nacre/material.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
#include "io.h"

/* Parent links keep closing a container O(1) in wide arrays (a million layers). */
#define JSMN_STATIC
#define JSMN_PARENT_LINKS
#include <jsmn.h>

#define MAX_FILE_BYTES ((size_t)16 << 20)
#define MAX_NESTING 128
#define MAX_LENGTH_UNITS 1e6
#define FORMAT_VERSION 1

/* ---------------------------------------------------------------- colour and small helpers */

static float srgb_to_linear(double c)
{
    return (float)(c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4));
}

static double linear_to_srgb(double l)
{
    return l <= 0.0031308 ? l * 12.92 : 1.055 * pow(l, 1.0 / 2.4) - 0.055;
}

static const struct {
    const char *name;
    double metres;
} unit_table[] = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"um", 1e-6}};

static const char *const lighting_names[NACRE_LIGHTING_COUNT] = {"lightmap", "normal-taps",
                                                                 "blurred-normal"};

static void layer_defaults(nacre_layer *L)
{
    memset(L, 0, sizeof *L);
    L->base_source = NACRE_SOURCE_CONSTANT;
    for (int i = 0; i < 3; i++) {
        L->base_color[i] = srgb_to_linear(0.8);
        L->tint[i] = 1.0f;
    }
    L->opacity_source = NACRE_SOURCE_CONSTANT;
    L->opacity = 1.0f;
    L->normal_strength = 1.0f;
    L->blur = 1.0f;
}

/* Everything but the heap strings (name, units) and the layers. */
static nacre_material *material_new(void)
{
    nacre_material *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    m->version = FORMAT_VERSION;
    m->lighting = NACRE_LIGHTING_LIGHTMAP;
    m->lightmap_size = 512;
    m->taps = 12;
    m->unit_m = 0.001f;
    m->specular_strength = 0.0f;
    m->specular_power = 64.0f;
    for (int i = 0; i < 3; i++) m->ambient[i] = 0.03f;
    m->view_falloff_m = 0.0f;
    m->interlayer_shadowing = true;
    m->blur_per_depth = 1.0f;
    return m;
}

/* ---------------------------------------------------------------- locations and messages */

typedef struct mctx {
    const char *s; /* comment-blanked private copy, NUL-terminated */
    size_t len;
    const char *file; /* name used in messages */
    const char *base_dir;
    jsmntok_t *tok;
    int ntok;
    nacre_error *err;
    /* A forward-moving line cursor: the walker asks in document order, so locating every
     * texture path stays linear in the file size. */
    size_t loc_off;
    int loc_line, loc_col;
} mctx;

static nacre_srcloc loc_at(mctx *c, size_t off)
{
    if (off > c->len) off = c->len;
    if (off < c->loc_off) {
        c->loc_off = 0;
        c->loc_line = 1;
        c->loc_col = 1;
    }
    for (size_t i = c->loc_off; i < off; i++) {
        if (c->s[i] == '\n') {
            c->loc_line++;
            c->loc_col = 1;
        } else {
            c->loc_col++;
        }
    }
    c->loc_off = off;
    return (nacre_srcloc){c->loc_line, c->loc_col};
}

static nacre_result perr(mctx *c, size_t off, const char *fmt, ...) NACRE_PRINTF(3, 4);
static nacre_result perr(mctx *c, size_t off, const char *fmt, ...)
{
    char msg[800];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    nacre_srcloc l = loc_at(c, off);
    return NACRE_ERR(c->err, NACRE_ERROR_PARSE, "%s:%d:%d: %s", c->file, l.line, l.col, msg);
}

static nacre_result oom(const mctx *c)
{
    return NACRE_ERR(c->err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", c->file);
}

/* Copies n bytes of s for a message: control bytes as \xNN, long text cut at a UTF-8 boundary
 * and marked with "...". */
static const char *show(const char *s, size_t n, char *buf, size_t cap)
{
    size_t o = 0, char_start = 0;
    for (size_t i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)s[i];
        bool cont = (ch & 0xC0) == 0x80;
        if (!cont) char_start = o;
        if (o + 8 >= cap) {
            if (cont) o = char_start;
            memcpy(buf + o, "...", 4);
            return buf;
        }
        if (ch < 0x20 || ch == 0x7f) {
            o += (size_t)snprintf(buf + o, cap - o, "\\x%02x", ch);
        } else {
            buf[o++] = (char)ch;
        }
    }
    buf[o] = '\0';
    return buf;
}

/* One byte of input as a message names it. */
static const char *byte_desc(unsigned char ch, char buf[16])
{
    if (ch > 0x20 && ch < 0x7f) {
        snprintf(buf, 16, "'%c'", ch);
    } else {
        snprintf(buf, 16, "byte 0x%02x", ch);
    }
    return buf;
}

/* ---------------------------------------------------------------- comments */

/* Blanks // and block comments (and a UTF-8 byte-order mark) to spaces, outside strings.
 * An unterminated block comment is left as it is: the syntax check then meets its "/" and
 * reports it there, after any earlier error. Strings also end at a raw newline here, as the
 * syntax check stops at one too, so the two agree on what is a string up to the first error. */
static void blank_comments(char *s, size_t len)
{
    size_t p = 0;
    if (len >= 3 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
        (unsigned char)s[2] == 0xBF) {
        memset(s, ' ', 3);
        p = 3;
    }
    while (p < len) {
        char ch = s[p];
        if (ch == '"') {
            p++;
            while (p < len && s[p] != '"' && s[p] != '\n') p += s[p] == '\\' ? 2 : 1;
            p++;
        } else if (ch == '/' && p + 1 < len && s[p + 1] == '/') {
            while (p < len && s[p] != '\n') s[p++] = ' ';
        } else if (ch == '/' && p + 1 < len && s[p + 1] == '*') {
            size_t q = p + 2;
            while (q + 1 < len && !(s[q] == '*' && s[q + 1] == '/')) q++;
            if (q + 1 >= len) return; /* unterminated */
            for (size_t i = p; i < q + 2; i++)
                if (s[i] != '\n') s[i] = ' ';
            p = q + 2;
        } else {
            p++;
        }
    }
}

/* ---------------------------------------------------------------- syntax check */

/* Length of the valid UTF-8 sequence at s (n bytes available), or 0. */
static size_t utf8_len(const unsigned char *s, size_t n)
{
    unsigned char b = s[0];
    size_t need;
    unsigned char lo = 0x80, hi = 0xBF; /* allowed range of the second byte */
    if (b < 0x80) return 1;
    if (b >= 0xC2 && b <= 0xDF) need = 1;
    else if (b == 0xE0) need = 2, lo = 0xA0;
    else if (b >= 0xE1 && b <= 0xEC) need = 2;
    else if (b == 0xED) need = 2, hi = 0x9F; /* no UTF-16 surrogates */
    else if (b >= 0xEE && b <= 0xEF) need = 2;
    else if (b == 0xF0) need = 3, lo = 0x90;
    else if (b >= 0xF1 && b <= 0xF3) need = 3;
    else if (b == 0xF4) need = 3, hi = 0x8F; /* nothing past U+10FFFF */
    else return 0;
    if (n < need + 1) return 0;
    if (s[1] < lo || s[1] > hi) return 0;
    for (size_t i = 2; i <= need; i++)
        if ((s[i] & 0xC0) != 0x80) return 0;
    return need + 1;
}

static int hex_digit(unsigned char ch)
{
    if (ch >= '0' && ch <= '9') return ch - '0';
    if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
    return -1;
}

/* The 4 hex digits at s[p..] (bounded by len), or -1. */
static long hex4(const unsigned char *s, size_t p, size_t len)
{
    long v = 0;
    if (p + 4 > len) return -1;
    for (int i = 0; i < 4; i++) {
        int d = hex_digit(s[p + i]);
        if (d < 0) return -1;
        v = v * 16 + d;
    }
    return v;
}

/* Checks the string whose opening quote is at p; *end is just past its closing quote. */
static nacre_result check_string(mctx *c, size_t p, size_t *end)
{
    const unsigned char *s = (const unsigned char *)c->s;
    size_t start = p++;
    char d[16];
    for (;;) {
        if (p >= c->len) {
            nacre_srcloc l = loc_at(c, start);
            return perr(c, c->len, "unexpected end of file (the string at %d:%d is not closed)",
                        l.line, l.col);
        }
        unsigned char ch = s[p];
        if (ch == '"') {
            *end = p + 1;
            return NACRE_OK;
        }
        if (ch == '\\') {
            if (p + 1 >= c->len) { /* the file ends after the backslash */
                p++;
                continue;
            }
            unsigned char e = s[p + 1];
            if (e && strchr("\"\\/bfnrt", e)) {
                p += 2;
                continue;
            }
            if (e != 'u') return perr(c, p, "invalid escape: backslash followed by %s", byte_desc(e, d));
            long cp = hex4(s, p + 2, c->len);
            if (cp < 0) return perr(c, p, "invalid \\u escape (expected 4 hex digits)");
            if (cp == 0) return perr(c, p, "\\u0000 is not allowed in strings");
            if (cp >= 0xDC00 && cp <= 0xDFFF)
                return perr(c, p, "invalid \\u escape: unpaired surrogate");
            if (cp >= 0xD800 && cp <= 0xDBFF) {
                long lo = (p + 7 < c->len && s[p + 6] == '\\' && s[p + 7] == 'u')
                              ? hex4(s, p + 8, c->len)
                              : -1;
                if (lo < 0xDC00 || lo > 0xDFFF)
                    return perr(c, p, "invalid \\u escape: unpaired surrogate");
                p += 12;
            } else {
                p += 6;
            }
            continue;
        }
        if (ch == '\n') return perr(c, p, "newline in string (missing closing quote?)");
        if (ch < 0x20) return perr(c, p, "control character 0x%02x in string", ch);
        size_t n = utf8_len(s + p, c->len - p);
        if (n == 0) return perr(c, p, "invalid UTF-8 in string (byte 0x%02x)", ch);
        p += n;
    }
}

static bool is_word_char(unsigned char ch)
{
    return ch > 0x20 && ch < 0x7f && !strchr(",:[]{}\"/'", ch);
}

static bool json_number_ok(const char *s, size_t n)
{
    size_t i = 0;
#define DIGIT(k) ((k) < n && s[k] >= '0' && s[k] <= '9')
    if (i < n && s[i] == '-') i++;
    if (i < n && s[i] == '0') {
        i++;
    } else if (DIGIT(i)) {
        while (DIGIT(i)) i++;
    } else {
        return false;
    }
    if (i < n && s[i] == '.') {
        i++;
        if (!DIGIT(i)) return false;
        while (DIGIT(i)) i++;
    }
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        if (i < n && (s[i] == '+' || s[i] == '-')) i++;
        if (!DIGIT(i)) return false;
        while (DIGIT(i)) i++;
    }
#undef DIGIT
    return i == n;
}

/* A bare word (number or literal) starting at p; *end is just past it. */
static nacre_result check_word(mctx *c, size_t p, size_t *end)
{
    const char *s = c->s;
    size_t q = p;
    while (q < c->len && is_word_char((unsigned char)s[q])) q++;
    size_t n = q - p;
    *end = q;
    if ((n == 4 && !memcmp(s + p, "true", 4)) || (n == 5 && !memcmp(s + p, "false", 5)) ||
        (n == 4 && !memcmp(s + p, "null", 4)))
        return NACRE_OK;
    bool numeric = s[p] == '-' || (s[p] >= '0' && s[p] <= '9');
    if (numeric && json_number_ok(s + p, n)) return NACRE_OK;

    /* NaN and Infinity in any case, with a sign, are a common slip: say so. */
    const char *w = s + p;
    size_t k = (w[0] == '-' || w[0] == '+') ? 1 : 0;
    char low[16] = {0};
    for (size_t i = k; i < n && i - k < sizeof low - 1; i++)
        low[i - k] = (char)((w[i] >= 'A' && w[i] <= 'Z') ? w[i] + 32 : w[i]);
    bool nonfinite = n - k < sizeof low &&
                     (!strcmp(low, "nan") || !strcmp(low, "inf") || !strcmp(low, "infinity"));
    char buf[80];
    return perr(c, p, "invalid %s \"%s\"%s", numeric ? "number" : "literal",
                show(s + p, n, buf, sizeof buf),
                nonfinite ? " (JSON has no NaN or Infinity)" : "");
}

static nacre_result check_syntax(mctx *c)
{
    const unsigned char *s = (const unsigned char *)c->s;
    size_t p = 0;
    unsigned char stack[MAX_NESTING];
    size_t open_at[MAX_NESTING];
    int depth = 0;
    enum { S_VALUE, S_VALUE_OR_CLOSE, S_KEY, S_KEY_OR_CLOSE, S_COLON, S_AFTER, S_DONE } st = S_VALUE;
    bool after_comma = false;
    char d[16];
    nacre_result r;

    while (p < c->len) {
        unsigned char ch = s[p];
        if (ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r') {
            p++;
            continue;
        }
        if (ch == '/') {
            if (p + 1 < c->len && s[p + 1] == '*') return perr(c, p, "unterminated block comment");
            return perr(c, p, "unexpected '/' (comments are // ... or /* ... */)");
        }
        if (ch == '\'' && st != S_COLON && st != S_AFTER && st != S_DONE)
            return perr(c, p, "strings must be in double quotes, not single quotes");

        bool closes = false; /* a '}' or ']' that closes the innermost container */
        switch (st) {
        case S_DONE:
            return perr(c, p, "trailing characters after the top-level value");
        case S_COLON:
            if (ch != ':') return perr(c, p, "expected ':' after the key, got %s", byte_desc(ch, d));
            p++;
            st = S_VALUE;
            after_comma = false;
            continue;
        case S_AFTER: {
            unsigned char close = stack[depth - 1] == '{' ? '}' : ']';
            if (ch == ',') {
                p++;
                st = stack[depth - 1] == '{' ? S_KEY : S_VALUE;
                after_comma = true;
                continue;
            }
            if (ch != close)
                return perr(c, p, "expected ',' or '%c', got %s", close, byte_desc(ch, d));
            closes = true;
            break;
        }
        case S_KEY:
        case S_KEY_OR_CLOSE:
            if (ch == '"') {
                size_t end;
                if ((r = check_string(c, p, &end))) return r;
                p = end;
                st = S_COLON;
                continue;
            }
            if (ch == '}' && st == S_KEY_OR_CLOSE) {
                closes = true;
                break;
            }
            if (st == S_KEY_OR_CLOSE)
                return perr(c, p, "expected a key string or '}', got %s", byte_desc(ch, d));
            return perr(c, p, "expected a key string, got %s%s", byte_desc(ch, d),
                        ch == '}' ? " (trailing comma?)" : "");
        case S_VALUE:
        case S_VALUE_OR_CLOSE:
            if (ch == ']' && st == S_VALUE_OR_CLOSE) {
                closes = true;
                break;
            }
            if (ch == '{' || ch == '[') {
                if (depth == MAX_NESTING)
                    return perr(c, p, "nesting too deep (the limit is %d levels)", MAX_NESTING);
                stack[depth] = ch;
                open_at[depth++] = p++;
                st = ch == '{' ? S_KEY_OR_CLOSE : S_VALUE_OR_CLOSE;
                continue;
            }
            size_t end;
            if (ch == '"') {
                if ((r = check_string(c, p, &end))) return r;
            } else if (is_word_char(ch)) {
                if ((r = check_word(c, p, &end))) return r;
            } else {
                return perr(c, p, "expected a value, got %s%s", byte_desc(ch, d),
                            after_comma && (ch == ']' || ch == '}') ? " (trailing comma?)" : "");
            }
            p = end;
            st = depth ? S_AFTER : S_DONE;
            continue;
        }
        if (closes) {
            depth--;
            p++;
            st = depth ? S_AFTER : S_DONE;
        }
    }
    if (st == S_DONE) return NACRE_OK;
    if (depth > 0) {
        nacre_srcloc l = loc_at(c, open_at[depth - 1]);
        return perr(c, c->len, "unexpected end of file (the '%c' at %d:%d is not closed)",
                    stack[depth - 1], l.line, l.col);
    }
    return perr(c, c->len, "unexpected end of file");
}

/* ---------------------------------------------------------------- tokens */

enum kind { K_OBJECT, K_ARRAY, K_STRING, K_NUMBER, K_BOOL, K_NULL };

static enum kind tok_kind(const mctx *c, int i)
{
    const jsmntok_t *t = &c->tok[i];
    switch (t->type) {
    case JSMN_OBJECT: return K_OBJECT;
    case JSMN_ARRAY: return K_ARRAY;
    case JSMN_STRING: return K_STRING;
    default: break;
    }
    char ch = c->s[t->start];
    return ch == 't' || ch == 'f' ? K_BOOL : ch == 'n' ? K_NULL : K_NUMBER;
}

static const char *kind_name(enum kind k)
{
    static const char *const names[] = {"an object", "an array", "a string",
                                        "a number",  "a boolean", "null"};
    return names[k];
}

/* Where a value starts: the opening quote of a string. */
static size_t tok_off(const mctx *c, int i)
{
    const jsmntok_t *t = &c->tok[i];
    return (size_t)(t->type == JSMN_STRING ? t->start - 1 : t->start);
}

/* Index of the token after i's whole subtree (tokens are in document order). */
static int tok_skip(const mctx *c, int i)
{
    int end = c->tok[i].end, j = i + 1;
    while (j < c->ntok && c->tok[j].start < end) j++;
    return j;
}

static const char *tok_raw(const mctx *c, int i, char *buf, size_t cap)
{
    const jsmntok_t *t = &c->tok[i];
    return show(c->s + t->start, (size_t)(t->end - t->start), buf, cap);
}

static size_t utf8_put(char *o, uint32_t cp)
{
    if (cp < 0x80) {
        o[0] = (char)cp;
        return 1;
    }
    if (cp < 0x800) {
        o[0] = (char)(0xC0 | (cp >> 6));
        o[1] = (char)(0x80 | (cp & 0x3F));
        return 2;
    }
    if (cp < 0x10000) {
        o[0] = (char)(0xE0 | (cp >> 12));
        o[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
        o[2] = (char)(0x80 | (cp & 0x3F));
        return 3;
    }
    o[0] = (char)(0xF0 | (cp >> 18));
    o[1] = (char)(0x80 | ((cp >> 12) & 0x3F));
    o[2] = (char)(0x80 | ((cp >> 6) & 0x3F));
    o[3] = (char)(0x80 | (cp & 0x3F));
    return 4;
}

/* The string token's value with escapes decoded (already validated), heap-allocated. Escapes
 * never grow: \uXXXX is 6 bytes for at most 3, a surrogate pair 12 for 4. */
static char *tok_decode(const mctx *c, int i)
{
    const jsmntok_t *t = &c->tok[i];
    const unsigned char *s = (const unsigned char *)c->s + t->start;
    size_t n = (size_t)(t->end - t->start), o = 0;
    char *out = malloc(n + 1);
    if (!out) return NULL;
    for (size_t k = 0; k < n;) {
        if (s[k] != '\\') {
            out[o++] = (char)s[k++];
            continue;
        }
        unsigned char e = s[k + 1];
        k += 2;
        switch (e) {
        case 'b': out[o++] = '\b'; break;
        case 'f': out[o++] = '\f'; break;
        case 'n': out[o++] = '\n'; break;
        case 'r': out[o++] = '\r'; break;
        case 't': out[o++] = '\t'; break;
        case 'u': {
            uint32_t cp = (uint32_t)hex4(s, k, n);
            k += 4;
            if (cp >= 0xD800 && cp <= 0xDBFF) {
                uint32_t lo = (uint32_t)hex4(s, k + 2, n);
                k += 6;
                cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            }
            o += utf8_put(out + o, cp);
            break;
        }
        default: out[o++] = (char)e; break; /* " \ / */
        }
    }
    out[o] = '\0';
    return out;
}

/* ---------------------------------------------------------------- typed values */

static nacre_result tok_number(mctx *c, int i, double *out)
{
    enum kind k = tok_kind(c, i);
    if (k != K_NUMBER) return perr(c, tok_off(c, i), "expected a number, got %s", kind_name(k));
    const jsmntok_t *t = &c->tok[i];
    size_t n = (size_t)(t->end - t->start);
    /* strtod follows the C locale's decimal point; the file always uses '.'. */
    const char *dp = localeconv()->decimal_point;
    size_t dpn = dp && *dp ? strlen(dp) : 1;
    char small[96], *buf = small;
    if (n * dpn + 1 > sizeof small && !(buf = malloc(n * dpn + 1))) return oom(c);
    size_t o = 0;
    for (size_t j = 0; j < n; j++) {
        char ch = c->s[t->start + (int)j];
        if (ch == '.' && dp && *dp) {
            memcpy(buf + o, dp, dpn);
            o += dpn;
        } else {
            buf[o++] = ch;
        }
    }
    buf[o] = '\0';
    double v = strtod(buf, NULL);
    if (buf != small) free(buf);
    if (!isfinite(v)) {
        char raw[64];
        return perr(c, tok_off(c, i), "number out of range: %s", tok_raw(c, i, raw, sizeof raw));
    }
    *out = v + 0.0; /* -0 -> 0 */
    return NACRE_OK;
}

static nacre_result tok_number_in(mctx *c, int i, const char *label, double lo, double hi,
                                  double *out)
{
    nacre_result r = tok_number(c, i, out);
    if (r) return r;
    if (*out < lo || *out > hi) {
        char raw[64];
        return perr(c, tok_off(c, i), "\"%s\" must be in [%.10g, %.10g], got %s", label, lo, hi,
                    tok_raw(c, i, raw, sizeof raw));
    }
    return NACRE_OK;
}

static nacre_result tok_int(mctx *c, int i, const char *label, int *out)
{
    double v = 0;
    nacre_result r = tok_number(c, i, &v);
    if (r) return r;
    if (v != floor(v)) {
        char raw[64];
        return perr(c, tok_off(c, i), "\"%s\" must be an integer, got %s", label,
                    tok_raw(c, i, raw, sizeof raw));
    }
    *out = v > INT_MAX ? INT_MAX : v < INT_MIN ? INT_MIN : (int)v;
    return NACRE_OK;
}

static nacre_result tok_string(mctx *c, int i, char **out)
{
    enum kind k = tok_kind(c, i);
    if (k != K_STRING) return perr(c, tok_off(c, i), "expected a string, got %s", kind_name(k));
    if (!(*out = tok_decode(c, i))) return oom(c);
    return NACRE_OK;
}

/* [r, g, b]: the caller has checked it is an array. */
static nacre_result tok_rgb(mctx *c, int i, const char *label, double lo, double hi, double v[3])
{
    if (c->tok[i].size != 3)
        return perr(c, tok_off(c, i), "expected 3 numbers [r, g, b], got %d", c->tok[i].size);
    for (int k = 0; k < 3; k++) {
        int e = i + 1 + k; /* each earlier element was a number: one token */
        nacre_result r = tok_number(c, e, &v[k]);
        if (r) return r;
        if (v[k] < lo || v[k] > hi) {
            char raw[64];
            return perr(c, tok_off(c, e), "\"%s\" components must be in [%.10g, %.10g], got %s",
                        label, lo, hi, tok_raw(c, e, raw, sizeof raw));
        }
    }
    return NACRE_OK;
}

static char *resolve_path(const char *base_dir, const char *rel)
{
    if (rel[0] == '/' || !base_dir || !*base_dir) return strdup(rel);
    size_t a = strlen(base_dir), b = strlen(rel);
    bool slash = base_dir[a - 1] != '/';
    char *p = malloc(a + slash + b + 1);
    if (!p) return NULL;
    memcpy(p, base_dir, a);
    if (slash) p[a] = '/';
    memcpy(p + a + slash, rel, b + 1);
    return p;
}

/* A texture path (the caller has checked it is a string): resolved, opened, located. */
static nacre_result tok_texture(mctx *c, int i, char **path, nacre_srcloc *loc, int *channels)
{
    size_t off = tok_off(c, i);
    char *rel = tok_decode(c, i);
    if (!rel) return oom(c);
    if (!*rel) {
        free(rel);
        return perr(c, off, "empty texture path");
    }
    char *full = resolve_path(c->base_dir, rel);
    if (!full) {
        free(rel);
        return oom(c);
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
        nacre_result r = perr(c, off, "cannot read texture \"%s\": %s",
                              show(rel, strlen(rel), shown, sizeof shown), n ? why : "unknown error");
        free(rel);
        free(full);
        return r;
    }
    free(rel);
    free(*path); /* none: duplicate keys are errors; kept for safety */
    *path = full;
    *loc = loc_at(c, off);
    if (channels) *channels = ch;
    return NACRE_OK;
}

/* ---------------------------------------------------------------- objects and keys */

#define MAX_KEYS 16

typedef struct keys {
    int next; /* token index of the next key */
    int left; /* keys not yet visited */
    unsigned seen;
    size_t seen_off[MAX_KEYS];
} keys;

static void keys_begin(keys *k, const mctx *c, int obj)
{
    k->next = obj + 1;
    k->left = c->tok[obj].size;
    k->seen = 0;
}

/* Next key of the object: *which is its index in names, -1 after the last. Unknown and
 * repeated keys are errors at the key. `where` prefixes "key" in the message ("layer "). */
static nacre_result keys_next(mctx *c, keys *k, const char *const *names, int count,
                              const char *where, int *which, int *key, int *val)
{
    *which = -1;
    if (k->left == 0) return NACRE_OK;
    int ki = k->next, vi = ki + 1;
    k->next = tok_skip(c, vi);
    k->left--;
    char *name = tok_decode(c, ki);
    if (!name) return oom(c);
    int w = -1;
    for (int j = 0; j < count; j++)
        if (!strcmp(name, names[j])) w = j;
    size_t off = tok_off(c, ki);
    nacre_result r = NACRE_OK;
    char shown[96];
    if (w < 0) {
        r = perr(c, off, "unknown %skey \"%s\"", where, show(name, strlen(name), shown, sizeof shown));
    } else if (k->seen & (1u << w)) {
        nacre_srcloc first = loc_at(c, k->seen_off[w]);
        r = perr(c, off, "duplicate key \"%s\" (first at %d:%d)", names[w], first.line, first.col);
    } else {
        k->seen |= 1u << w;
        k->seen_off[w] = off;
        *which = w;
        *key = ki;
        *val = vi;
    }
    free(name);
    return r;
}

/* ---------------------------------------------------------------- layers */

enum {
    L_NAME, L_BASE, L_OPACITY, L_OPACITY_SCALE, L_NORMAL, L_NORMAL_STRENGTH, L_DEPTH, L_TINT,
    L_BLUR, L_COUNT
};
static const char *const layer_keys[L_COUNT] = {"name",  "base", "opacity", "opacity_scale",
                                                "normal", "normal_strength", "depth", "tint",
                                                "blur"};

static nacre_result parse_layer(mctx *c, int obj, int index, nacre_layer *L, double *depth)
{
    keys k;
    keys_begin(&k, c, obj);
    int base_channels = 0;
    size_t opacity_off = 0, scale_off = 0;
    bool has_scale = false;
    double scale = 1.0, v = 0, rgb[3] = {0};
    char raw[64];
    for (;;) {
        int w, ki, vi;
        nacre_result r = keys_next(c, &k, layer_keys, L_COUNT, "layer ", &w, &ki, &vi);
        if (r) return r;
        if (w < 0) break;
        enum kind kd = tok_kind(c, vi);
        size_t off = tok_off(c, vi);
        switch (w) {
        case L_NAME:
            r = tok_string(c, vi, &L->name);
            break;
        case L_BASE:
            if (kd == K_STRING) {
                r = tok_texture(c, vi, &L->base_path, &L->base_loc, &base_channels);
                if (!r) L->base_source = NACRE_SOURCE_MAP;
            } else if (kd == K_ARRAY) {
                if (!(r = tok_rgb(c, vi, "base", 0, 1, rgb)))
                    for (int j = 0; j < 3; j++) L->base_color[j] = srgb_to_linear(rgb[j]);
                L->base_loc = loc_at(c, off);
            } else {
                r = perr(c, off, "expected a texture path or an [r, g, b] array, got %s",
                         kind_name(kd));
            }
            break;
        case L_OPACITY:
            opacity_off = off;
            if (kd == K_NUMBER) {
                if (!(r = tok_number_in(c, vi, "opacity", 0, 1, &v))) L->opacity = (float)v;
                L->opacity_loc = loc_at(c, off);
            } else if (kd == K_STRING) {
                char *s = tok_decode(c, vi);
                if (!s) return oom(c);
                bool alpha = !strcmp(s, "base.a");
                free(s);
                if (alpha) {
                    L->opacity_source = NACRE_SOURCE_BASE_ALPHA;
                    L->opacity_loc = loc_at(c, off);
                } else if (!(r = tok_texture(c, vi, &L->opacity_path, &L->opacity_loc, NULL))) {
                    L->opacity_source = NACRE_SOURCE_MAP;
                }
            } else {
                r = perr(c, off, "expected a number, a texture path or \"base.a\", got %s",
                         kind_name(kd));
            }
            break;
        case L_OPACITY_SCALE:
            r = tok_number_in(c, vi, "opacity_scale", 0, 1, &scale);
            has_scale = true;
            scale_off = tok_off(c, ki);
            break;
        case L_NORMAL:
            if (kd != K_STRING)
                r = perr(c, off, "expected a texture path, got %s", kind_name(kd));
            else
                r = tok_texture(c, vi, &L->normal_path, &L->normal_loc, NULL);
            break;
        case L_NORMAL_STRENGTH:
            if (!(r = tok_number_in(c, vi, "normal_strength", 0, 10, &v)))
                L->normal_strength = (float)v;
            break;
        case L_DEPTH:
            r = tok_number_in(c, vi, "depth", 0, MAX_LENGTH_UNITS, depth);
            if (!r && index == 0 && *depth != 0)
                r = perr(c, off, "layer 0 is the outer surface; its \"depth\" must be 0, got %s",
                         tok_raw(c, vi, raw, sizeof raw));
            break;
        case L_TINT:
            if (kd != K_ARRAY)
                r = perr(c, off, "expected an [r, g, b] array, got %s", kind_name(kd));
            else if (!(r = tok_rgb(c, vi, "tint", 0, 1, rgb)))
                for (int j = 0; j < 3; j++) L->tint[j] = srgb_to_linear(rgb[j]);
            break;
        case L_BLUR:
            if (!(r = tok_number_in(c, vi, "blur", 0, 1000, &v))) L->blur = (float)v;
            break;
        }
        if (r) return r;
    }
    if (L->opacity_source == NACRE_SOURCE_BASE_ALPHA) {
        if (L->base_source != NACRE_SOURCE_MAP)
            return perr(c, opacity_off, "\"opacity\": \"base.a\" needs \"base\" to be a texture");
        if (base_channels != 2 && base_channels < 4)
            return perr(c, opacity_off,
                        "\"opacity\": \"base.a\" but the base texture has no alpha channel "
                        "(%d channels)", base_channels);
    }
    if (has_scale) {
        if (L->opacity_source == NACRE_SOURCE_CONSTANT)
            return perr(c, scale_off,
                        "\"opacity_scale\" needs \"opacity\" to be a texture or \"base.a\"");
        L->opacity = (float)scale;
    }
    return NACRE_OK;
}

/* ---------------------------------------------------------------- the top-level object */

enum {
    T_NACRE, T_NAME, T_LIGHTING, T_LIGHTMAP_SIZE, T_TAPS, T_UNITS, T_AMBIENT, T_SPECULAR,
    T_VIEW_FALLOFF, T_SHADOWING, T_BLUR_PER_DEPTH, T_LAYERS, T_COUNT
};
static const char *const top_keys[T_COUNT] = {
    "nacre",    "name",         "lighting",     "lightmap_size",        "taps",           "units",
    "ambient",  "specular",     "view_falloff", "interlayer_shadowing", "blur_per_depth", "layers"};

static const char *const specular_keys[] = {"strength", "power"};

/* The version comes first: a newer file's other keys may mean nothing to this reader. */
static nacre_result check_version(mctx *c)
{
    int ki = 1;
    for (int n = 0; n < c->tok[0].size; n++, ki = tok_skip(c, ki + 1)) {
        char *name = tok_decode(c, ki);
        if (!name) return oom(c);
        bool is_version = !strcmp(name, "nacre");
        free(name);
        if (!is_version) continue;
        int v;
        nacre_result r = tok_int(c, ki + 1, "nacre", &v);
        if (r) return r;
        if (v != FORMAT_VERSION) {
            char raw[64];
            return perr(c, tok_off(c, ki + 1),
                        "unsupported format version %s (this build reads version %d)",
                        tok_raw(c, ki + 1, raw, sizeof raw), FORMAT_VERSION);
        }
        return NACRE_OK;
    }
    return perr(c, tok_off(c, 0), "missing required key \"nacre\"");
}

static nacre_result parse_specular(mctx *c, int vi, nacre_material *m)
{
    enum kind kd = tok_kind(c, vi);
    double v = 0;
    nacre_result r;
    if (kd == K_NUMBER) {
        if ((r = tok_number_in(c, vi, "specular", 0, 1000, &v))) return r;
        m->specular_strength = (float)v;
        return NACRE_OK;
    }
    if (kd != K_OBJECT)
        return perr(c, tok_off(c, vi), "expected a number or an object, got %s", kind_name(kd));
    keys k;
    keys_begin(&k, c, vi);
    for (;;) {
        int w, ki, ei;
        if ((r = keys_next(c, &k, specular_keys, 2, "specular ", &w, &ki, &ei))) return r;
        if (w < 0) return NACRE_OK;
        if (w == 0) {
            if ((r = tok_number_in(c, ei, "strength", 0, 1000, &v))) return r;
            m->specular_strength = (float)v;
        } else {
            if ((r = tok_number_in(c, ei, "power", 1, 10000, &v))) return r;
            m->specular_power = (float)v;
        }
    }
}

static nacre_result parse_top(mctx *c, nacre_material *m)
{
    enum kind k0 = tok_kind(c, 0);
    if (k0 != K_OBJECT)
        return perr(c, tok_off(c, 0), "the top level must be an object, got %s", kind_name(k0));
    nacre_result r = check_version(c);
    if (r) return r;

    double depth[NACRE_MAX_LAYERS] = {0}, falloff = 0, v = 0, rgb[3] = {0};
    int unit = 2; /* mm */
    bool have_layers = false;
    char raw[64], shown[96];
    keys k;
    keys_begin(&k, c, 0);
    for (;;) {
        int w, ki, vi, n;
        if ((r = keys_next(c, &k, top_keys, T_COUNT, "", &w, &ki, &vi))) return r;
        if (w < 0) break;
        enum kind kd = tok_kind(c, vi);
        size_t off = tok_off(c, vi);
        char *s = NULL;
        switch (w) {
        case T_NACRE:
            break; /* checked first */
        case T_NAME:
            r = tok_string(c, vi, &m->name);
            break;
        case T_LIGHTING:
            if ((r = tok_string(c, vi, &s))) break;
            if (!nacre_lighting_from_name(s, &m->lighting))
                r = perr(c, off,
                         "\"lighting\" must be one of \"lightmap\", \"normal-taps\", "
                         "\"blurred-normal\", got \"%s\"", show(s, strlen(s), shown, sizeof shown));
            break;
        case T_LIGHTMAP_SIZE:
            if ((r = tok_int(c, vi, "lightmap_size", &n))) break;
            if (n < 16 || n > 4096 || (n & (n - 1)))
                r = perr(c, off, "\"lightmap_size\" must be a power of two in [16, 4096], got %s",
                         tok_raw(c, vi, raw, sizeof raw));
            m->lightmap_size = n;
            break;
        case T_TAPS:
            if ((r = tok_int(c, vi, "taps", &n))) break;
            if (n != 1 && n != 4 && n != 8 && n != 12 && n != 16 && n != 32 && n != 64)
                r = perr(c, off, "\"taps\" must be one of 1, 4, 8, 12, 16, 32, 64, got %s",
                         tok_raw(c, vi, raw, sizeof raw));
            m->taps = n;
            break;
        case T_UNITS:
            if ((r = tok_string(c, vi, &s))) break;
            unit = -1;
            for (int j = 0; j < 4; j++)
                if (!strcmp(s, unit_table[j].name)) unit = j;
            if (unit < 0)
                r = perr(c, off, "\"units\" must be one of \"m\", \"cm\", \"mm\", \"um\", got \"%s\"",
                         show(s, strlen(s), shown, sizeof shown));
            break;
        case T_AMBIENT:
            if (kd == K_NUMBER) {
                if (!(r = tok_number_in(c, vi, "ambient", 0, 1000, &v)))
                    for (int j = 0; j < 3; j++) m->ambient[j] = (float)v;
            } else if (kd == K_ARRAY) {
                if (!(r = tok_rgb(c, vi, "ambient", 0, 1000, rgb)))
                    for (int j = 0; j < 3; j++) m->ambient[j] = (float)rgb[j];
            } else {
                r = perr(c, off, "expected a number or an [r, g, b] array, got %s", kind_name(kd));
            }
            break;
        case T_SPECULAR:
            r = parse_specular(c, vi, m);
            break;
        case T_VIEW_FALLOFF:
            r = tok_number_in(c, vi, "view_falloff", 0, MAX_LENGTH_UNITS, &falloff);
            break;
        case T_SHADOWING:
            if (kd != K_BOOL)
                r = perr(c, off, "expected true or false, got %s", kind_name(kd));
            else
                m->interlayer_shadowing = c->s[c->tok[vi].start] == 't';
            break;
        case T_BLUR_PER_DEPTH:
            if (!(r = tok_number_in(c, vi, "blur_per_depth", 0, 1000, &v)))
                m->blur_per_depth = (float)v;
            break;
        case T_LAYERS:
            if (kd != K_ARRAY) {
                r = perr(c, off, "expected an array of layers, got %s", kind_name(kd));
                break;
            }
            /* The size is known before any element is looked at. */
            n = c->tok[vi].size;
            if (n == 0) {
                r = perr(c, off, "\"layers\" is empty (at least 1 layer is required)");
                break;
            }
            if (n > NACRE_MAX_LAYERS) {
                r = perr(c, off, "too many layers: %d (the maximum is %d)", n, NACRE_MAX_LAYERS);
                break;
            }
            for (int li = 0, e = vi + 1; li < n && !r; li++, e = tok_skip(c, e)) {
                enum kind ke = tok_kind(c, e);
                layer_defaults(&m->layers[li]);
                m->layer_count = li + 1; /* so destroy frees what this layer holds */
                if (ke != K_OBJECT)
                    r = perr(c, tok_off(c, e), "expected a layer object, got %s", kind_name(ke));
                else
                    r = parse_layer(c, e, li, &m->layers[li], &depth[li]);
            }
            have_layers = true;
            break;
        }
        free(s);
        if (r) return r;
    }
    if (!have_layers) return perr(c, tok_off(c, 0), "missing required key \"layers\"");

    if (!(m->units = strdup(unit_table[unit].name))) return oom(c);
    m->unit_m = (float)unit_table[unit].metres;
    for (int li = 0; li < m->layer_count; li++)
        m->layers[li].depth_m = (float)(depth[li] * unit_table[unit].metres);
    m->view_falloff_m = (float)(falloff * unit_table[unit].metres);
    return NACRE_OK;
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
    if (len > MAX_FILE_BYTES)
        return NACRE_ERR(err, NACRE_ERROR_PARSE,
                         "%s:1:1: file too large: %zu bytes (the limit is 16 MiB)", file, len);

    mctx c = {.len = len, .file = file, .base_dir = base_dir, .err = err, .loc_line = 1,
              .loc_col = 1};
    nacre_material *m = NULL;
    nacre_result r = NACRE_OK;
    char *s = malloc(len + 1);
    if (!s) return oom(&c);
    memcpy(s, text, len);
    s[len] = '\0';
    c.s = s;
    blank_comments(s, len);
    if ((r = check_syntax(&c))) goto done;

    jsmn_parser p;
    jsmn_init(&p);
    int n = jsmn_parse(&p, s, len, NULL, 0);
    if (n > 0 && !(c.tok = calloc((size_t)n, sizeof *c.tok))) {
        r = oom(&c);
        goto done;
    }
    jsmn_init(&p);
    int got = n > 0 ? jsmn_parse(&p, s, len, c.tok, (unsigned)n) : n;
    c.ntok = got;
    if (got != n || got <= 0) {
        /* Not expected after the syntax check; kept so jsmn's verdicts still read well. */
        if (got == JSMN_ERROR_PART || n == JSMN_ERROR_PART)
            r = perr(&c, len, "unexpected end of file");
        else if (got == JSMN_ERROR_INVAL || n == JSMN_ERROR_INVAL)
            r = perr(&c, p.pos, "invalid JSON");
        else
            r = perr(&c, 0, "internal error: JSON tokenizer disagrees with the syntax check");
        goto done;
    }

    if (!(m = material_new())) {
        r = oom(&c);
        goto done;
    }
    if ((r = parse_top(&c, m))) goto done;
    if (!m->name && !(m->name = default_name(file))) r = oom(&c);

done:
    free(c.tok);
    free(s);
    if (r) {
        nacre_material_destroy(m);
        return r;
    }
    *out = m;
    return NACRE_OK;
}

nacre_result nacre_material_load(const char *path, nacre_material **out, nacre_error *err)
{
    if (!out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_load: out is NULL");
    *out = NULL;
    if (!path) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_material_load: path is NULL");

    char why[256];
    /* O_NONBLOCK: a FIFO opens at once (and is refused below) instead of waiting for a writer. */
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0) {
        int e = errno;
        if (fd >= 0) close(fd);
        if (strerror_r(e, why, sizeof why)) snprintf(why, sizeof why, "error %d", e);
        return NACRE_ERR(err, NACRE_ERROR_IO, "%s: cannot read: %s", path, why);
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        if (!S_ISDIR(st.st_mode)) snprintf(why, sizeof why, "not a regular file");
        else if (strerror_r(EISDIR, why, sizeof why)) snprintf(why, sizeof why, "is a directory");
        return NACRE_ERR(err, NACRE_ERROR_IO, "%s: cannot read: %s", path, why);
    }
    if ((uintmax_t)st.st_size > MAX_FILE_BYTES) {
        close(fd);
        return NACRE_ERR(err, NACRE_ERROR_PARSE,
                         "%s:1:1: file too large: %jd bytes (the limit is 16 MiB)", path,
                         (intmax_t)st.st_size);
    }

    /* Read to the end rather than trusting st_size; one byte past the limit tells "too big". */
    size_t cap = (size_t)st.st_size + 1, len = 0;
    char *buf = malloc(cap);
    int read_errno = 0;
    while (buf) {
        if (len == cap) {
            size_t ncap = cap * 2 > MAX_FILE_BYTES + 1 ? MAX_FILE_BYTES + 1 : cap * 2;
            if (ncap == cap) break;
            char *nb = realloc(buf, ncap);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap = ncap;
        }
        ssize_t got = read(fd, buf + len, cap - len);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) read_errno = errno;
        if (got <= 0) break;
        len += (size_t)got;
    }
    close(fd);
    if (!buf) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", path);
    if (read_errno) {
        free(buf);
        if (strerror_r(read_errno, why, sizeof why)) snprintf(why, sizeof why, "error %d", read_errno);
        return NACRE_ERR(err, NACRE_ERROR_IO, "%s: cannot read: %s", path, why);
    }
    if (len > MAX_FILE_BYTES) {
        free(buf);
        return NACRE_ERR(err, NACRE_ERROR_PARSE,
                         "%s:1:1: file too large: more than %zu bytes (the limit is 16 MiB)", path,
                         MAX_FILE_BYTES);
    }

    const char *slash = strrchr(path, '/');
    char *dir = NULL;
    if (slash && !(dir = strndup(path, slash == path ? 1 : (size_t)(slash - path)))) {
        free(buf);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", path);
    }
    nacre_result r = nacre_material_parse(buf, len, path, dir, out, err);
    free(buf);
    free(dir);
    if (r == NACRE_OK && !((*out)->path = strdup(path))) {
        nacre_material_destroy(*out);
        *out = NULL;
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", path);
    }
    return r;
}

nacre_material *nacre_material_create_default(int layers)
{
    if (layers < 1 || layers > NACRE_MAX_LAYERS) return NULL;
    nacre_material *m = material_new();
    if (!m) return NULL;
    m->name = strdup("default");
    m->units = strdup("mm");
    if (!m->name || !m->units) {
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

double nacre_material_total_depth(const nacre_material *m)
{
    double sum = 0;
    if (!m) return 0;
    for (int i = 0; i < m->layer_count; i++) sum += m->layers[i].depth_m;
    return sum;
}

const char *nacre_lighting_name(nacre_lighting l)
{
    return (unsigned)l < NACRE_LIGHTING_COUNT ? lighting_names[l] : "unknown";
}

bool nacre_lighting_from_name(const char *s, nacre_lighting *out)
{
    if (!s) return false;
    for (int i = 0; i < NACRE_LIGHTING_COUNT; i++) {
        if (!strcmp(s, lighting_names[i])) {
            if (out) *out = (nacre_lighting)i;
            return true;
        }
    }
    return false;
}

/* ---------------------------------------------------------------- summary */

typedef struct sbuf {
    char *buf;
    size_t cap, pos; /* pos counts what would have been written, like snprintf */
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) NACRE_PRINTF(2, 3);
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    bool room = b->buf && b->pos < b->cap;
    int n = vsnprintf(room ? b->buf + b->pos : NULL, room ? b->cap - b->pos : 0, fmt, ap);
    va_end(ap);
    if (n > 0) b->pos += (size_t)n;
}

/* Colours are shown as the file gives them: sRGB-encoded. */
static void sb_srgb(sbuf *b, const float c[3])
{
    sb_printf(b, "[%.3g %.3g %.3g]", linear_to_srgb(c[0]), linear_to_srgb(c[1]),
              linear_to_srgb(c[2]));
}

int nacre_material_summary(const nacre_material *m, char *buf, size_t len)
{
    sbuf b = {buf, len, 0};
    if (buf && len) buf[0] = '\0';
    if (!m) return 0;
    const char *u = m->units ? m->units : "m";
    double unit = m->unit_m > 0 ? m->unit_m : 1.0;

    sb_printf(&b, "material \"%s\" (format %d), %d layer%s, lighting %s, taps %d, light map %dx%d, "
                  "units %s\n",
              m->name ? m->name : "", m->version, m->layer_count, m->layer_count == 1 ? "" : "s",
              nacre_lighting_name(m->lighting), m->taps, m->lightmap_size, m->lightmap_size, u);
    if (m->specular_strength > 0)
        sb_printf(&b, "  specular %g (power %g)", m->specular_strength, m->specular_power);
    else
        sb_printf(&b, "  specular off");
    sb_printf(&b, ", ambient %g %g %g, shadowing %s, view falloff ", m->ambient[0], m->ambient[1],
              m->ambient[2], m->interlayer_shadowing ? "on" : "off");
    if (m->view_falloff_m > 0)
        sb_printf(&b, "%g %s", m->view_falloff_m / unit, u);
    else
        sb_printf(&b, "total depth");
    sb_printf(&b, ", blur per depth %g\n", m->blur_per_depth);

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
        sb_printf(&b, "    %*d %-*s  depth %g %s (total %g %s)  base ", index_w, i, name_w, qname,
                  L->depth_m / unit, u, total / unit, u);
        if (L->base_source == NACRE_SOURCE_MAP)
            sb_printf(&b, "%s", L->base_path);
        else
            sb_srgb(&b, L->base_color);
        if (L->opacity_source == NACRE_SOURCE_MAP)
            sb_printf(&b, "  opacity %s x%g", L->opacity_path, L->opacity);
        else if (L->opacity_source == NACRE_SOURCE_BASE_ALPHA)
            sb_printf(&b, "  opacity base.a x%g", L->opacity);
        else
            sb_printf(&b, "  opacity %g", L->opacity);
        if (L->normal_path) sb_printf(&b, "  normal %s x%g", L->normal_path, L->normal_strength);
        if (L->tint[0] != 1 || L->tint[1] != 1 || L->tint[2] != 1) {
            sb_printf(&b, "  tint ");
            sb_srgb(&b, L->tint);
        }
        sb_printf(&b, "  blur %g\n", L->blur);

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
    sb_printf(&b, "  textures: %d\n", ntex);
    return b.pos > INT_MAX ? INT_MAX : (int)b.pos;
}
