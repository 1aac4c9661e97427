/* json.c - a JSON document as located jsmn tokens and typed values (see json.h). */
#define _POSIX_C_SOURCE 200809L

#include "json.h"

#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Parent links keep closing a container O(1) in wide arrays (a million layers). */
#define JSMN_STATIC
#define JSMN_PARENT_LINKS
#include <jsmn.h>

#define TOK(d, i) (&((const jsmntok_t *)(d)->tok)[i])

/* ---------------------------------------------------------------- open and close */

/* "little-endian" or "big-endian" when the text is UTF-16: a byte-order mark, or JSON's ASCII
 * punctuation and keys with a NUL beside every byte of the first few. NULL otherwise. */
static const char *utf16_order(const unsigned char *t, size_t len)
{
    if (len >= 2 && t[0] == 0xFF && t[1] == 0xFE) return "little-endian";
    if (len >= 2 && t[0] == 0xFE && t[1] == 0xFF) return "big-endian";
    size_t n = len < 32 ? len & ~(size_t)1 : 32, even = 0, odd = 0;
    for (size_t i = 0; i < n; i += 2) {
        even += t[i] == 0 && t[i + 1] != 0;
        odd += t[i] != 0 && t[i + 1] == 0;
    }
    if (n >= 4 && odd == n / 2) return "little-endian";
    if (n >= 4 && even == n / 2) return "big-endian";
    return NULL;
}

nacre_result json_open(json_doc *d, const char *text, size_t len, const char *file, nacre_error *err)
{
    *d = (json_doc){.len = len, .file = file, .err = err, .loc_line = 1, .loc_col = 1};
    const char *order = utf16_order((const unsigned char *)text, len);
    if (order)
        return NACRE_ERR(err, NACRE_ERROR_PARSE,
                         "%s:1:1: the file is UTF-16 (%s); nacre reads UTF-8: convert it, e.g. with "
                         "iconv -f UTF-16 -t UTF-8", file, order);
    char *s = malloc(len + 1);
    if (!s) return json_oom(d);
    memcpy(s, text, len);
    s[len] = '\0';
    d->s = s;
    json_blank_comments(s, len);
    nacre_result r = json_check_syntax(d);
    if (r) goto fail;

    jsmn_parser p;
    jsmn_init(&p);
    int n = jsmn_parse(&p, s, len, NULL, 0);
    jsmntok_t *tok = NULL;
    if (n > 0 && !(tok = calloc((size_t)n, sizeof *tok))) {
        r = json_oom(d);
        goto fail;
    }
    d->tok = tok;
    jsmn_init(&p);
    int got = n > 0 ? jsmn_parse(&p, s, len, tok, (unsigned)n) : n;
    d->ntok = got;
    if (got != n || got <= 0) {
        /* Not expected after the syntax check; kept so jsmn's verdicts still read well. */
        if (got == JSMN_ERROR_PART || n == JSMN_ERROR_PART)
            r = json_error(d, len, "unexpected end of file");
        else if (got == JSMN_ERROR_INVAL || n == JSMN_ERROR_INVAL)
            r = json_error(d, p.pos, "invalid JSON");
        else
            r = json_error(d, 0, "internal error: JSON tokenizer disagrees with the syntax check");
        goto fail;
    }
    return NACRE_OK;
fail:
    json_close(d);
    return r;
}

void json_close(json_doc *d)
{
    free(d->tok);
    free((char *)d->s);
    d->tok = NULL;
    d->s = NULL;
    d->ntok = 0;
}

/* ---------------------------------------------------------------- tokens */

json_kind json_kind_of(const json_doc *d, int i)
{
    const jsmntok_t *t = TOK(d, i);
    switch (t->type) {
    case JSMN_OBJECT: return JSON_OBJECT;
    case JSMN_ARRAY: return JSON_ARRAY;
    case JSMN_STRING: return JSON_STRING;
    default: break;
    }
    char ch = d->s[t->start];
    return ch == 't' || ch == 'f' ? JSON_BOOL : ch == 'n' ? JSON_NULL : JSON_NUMBER;
}

const char *json_kind_name(json_kind k)
{
    static const char *const names[] = {"an object", "an array", "a string",
                                        "a number",  "a boolean", "null"};
    return names[k];
}

size_t json_off(const json_doc *d, int i)
{
    const jsmntok_t *t = TOK(d, i);
    return (size_t)(t->type == JSMN_STRING ? t->start - 1 : t->start);
}

int json_size(const json_doc *d, int i) { return TOK(d, i)->size; }

int json_skip(const json_doc *d, int i)
{
    int end = TOK(d, i)->end, j = i + 1;
    while (j < d->ntok && TOK(d, j)->start < end) j++;
    return j;
}

bool json_is_true(const json_doc *d, int i) { return d->s[TOK(d, i)->start] == 't'; }

const char *json_raw(const json_doc *d, int i, char *buf, size_t cap)
{
    const jsmntok_t *t = TOK(d, i);
    return json_show(d->s + t->start, (size_t)(t->end - t->start), buf, cap);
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

/* Escapes are already validated and never grow: \uXXXX is 6 bytes for at most 3, a surrogate
 * pair 12 for 4. */
char *json_decode(const json_doc *d, int i)
{
    const jsmntok_t *t = TOK(d, i);
    const unsigned char *s = (const unsigned char *)d->s + t->start;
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
            uint32_t cp = (uint32_t)json_hex4(s, k, n);
            k += 4;
            if (cp >= 0xD800 && cp <= 0xDBFF) {
                uint32_t lo = (uint32_t)json_hex4(s, k + 2, n);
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

nacre_result json_number(json_doc *d, int i, double *out)
{
    json_kind k = json_kind_of(d, i);
    if (k != JSON_NUMBER) return json_error(d, json_off(d, i), "expected a number, got %s", json_kind_name(k));
    const jsmntok_t *t = TOK(d, i);
    size_t n = (size_t)(t->end - t->start);
    /* strtod follows the C locale's decimal point; the file always uses '.'. */
    const char *dp = localeconv()->decimal_point;
    size_t dpn = dp && *dp ? strlen(dp) : 1;
    char small[96], *buf = small;
    if (n * dpn + 1 > sizeof small && !(buf = malloc(n * dpn + 1))) return json_oom(d);
    size_t o = 0;
    for (size_t j = 0; j < n; j++) {
        char ch = d->s[t->start + (int)j];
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
        return json_error(d, json_off(d, i), "number out of range: %s", json_raw(d, i, raw, sizeof raw));
    }
    *out = v + 0.0; /* -0 -> 0 */
    return NACRE_OK;
}

nacre_result json_number_in(json_doc *d, int i, const char *label, double lo, double hi, double *out)
{
    nacre_result r = json_number(d, i, out);
    if (r) return r;
    if (*out < lo || *out > hi) {
        char raw[64];
        return json_error(d, json_off(d, i), "\"%s\" must be in [%.10g, %.10g], got %s", label, lo, hi,
                          json_raw(d, i, raw, sizeof raw));
    }
    return NACRE_OK;
}

nacre_result json_int(json_doc *d, int i, const char *label, int *out)
{
    double v = 0;
    nacre_result r = json_number(d, i, &v);
    if (r) return r;
    if (v != floor(v)) {
        char raw[64];
        return json_error(d, json_off(d, i), "\"%s\" must be an integer, got %s", label,
                          json_raw(d, i, raw, sizeof raw));
    }
    *out = v > INT_MAX ? INT_MAX : v < INT_MIN ? INT_MIN : (int)v;
    return NACRE_OK;
}

nacre_result json_string(json_doc *d, int i, char **out)
{
    json_kind k = json_kind_of(d, i);
    if (k != JSON_STRING) return json_error(d, json_off(d, i), "expected a string, got %s", json_kind_name(k));
    if (!(*out = json_decode(d, i))) return json_oom(d);
    return NACRE_OK;
}

nacre_result json_rgb(json_doc *d, int i, const char *label, double lo, double hi, double v[3])
{
    if (json_size(d, i) != 3)
        return json_error(d, json_off(d, i), "expected 3 numbers [r, g, b], got %d", json_size(d, i));
    for (int k = 0; k < 3; k++) {
        int e = i + 1 + k; /* each earlier element was a number: one token */
        nacre_result r = json_number(d, e, &v[k]);
        if (r) return r;
        if (v[k] < lo || v[k] > hi) {
            char raw[64];
            return json_error(d, json_off(d, e), "\"%s\" components must be in [%.10g, %.10g], got %s", label,
                              lo, hi, json_raw(d, e, raw, sizeof raw));
        }
    }
    return NACRE_OK;
}

/* ---------------------------------------------------------------- object members */

void json_members_begin(json_members *k, const json_doc *d, int obj)
{
    k->next = obj + 1;
    k->left = json_size(d, obj);
    k->seen = 0;
}

bool json_members_next(json_members *k, const json_doc *d, int *key, int *val)
{
    if (k->left == 0) return false;
    *key = k->next;
    *val = k->next + 1;
    k->next = json_skip(d, *val);
    k->left--;
    return true;
}

nacre_result json_members_once(json_members *k, json_doc *d, int slot, int key, const char *name)
{
    size_t off = json_off(d, key);
    if (k->seen & (1u << slot)) {
        nacre_srcloc first = json_loc(d, k->seen_off[slot]);
        return json_error(d, off, "duplicate key \"%s\" (first at %d:%d)", name, first.line, first.col);
    }
    k->seen |= 1u << slot;
    k->seen_off[slot] = off;
    return NACRE_OK;
}
