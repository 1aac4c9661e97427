/* json.h - internal: strict JSON with located tokens, for the material parser.
 *
 * A document is opened in four steps, each pinning its errors to a byte of the text:
 *   1. a private, NUL-terminated copy;
 *   2. comments blanked to spaces, keeping every byte offset and newline (json_syntax.c);
 *   3. a strict, iterative syntax check (json_syntax.c): jsmn alone accepts missing commas and
 *      colons and bare words, and its search for the bracket a ']' closes walks up the open
 *      containers, so nesting is capped;
 *   4. jsmn tokens (json.c), walked by index: 0 is the top-level value, the rest follow in
 *      document order.
 * Every error is "file:line:col: message" with code NACRE_ERROR_PARSE.
 */
#ifndef NACRE_JSON_H
#define NACRE_JSON_H

#include <stdbool.h>
#include <stddef.h>

#include "error.h"
#include "nacre/material.h" /* nacre_srcloc */

#define JSON_MAX_BYTES ((size_t)16 << 20)
#define JSON_MAX_NESTING 128
#define JSON_MAX_KEYS 32 /* per object, for duplicate detection (the top level has 18 keys) */

typedef enum json_kind { JSON_OBJECT, JSON_ARRAY, JSON_STRING, JSON_NUMBER, JSON_BOOL, JSON_NULL } json_kind;

typedef struct json_doc {
    const char *s;    /* comment-blanked private copy, NUL-terminated */
    size_t len;
    const char *file; /* name used in messages */
    nacre_error *err;
    void *tok;        /* jsmntok_t[ntok]; jsmn's typedef is anonymous, so it cannot be named here */
    int ntok;
    /* A forward-moving line cursor: callers ask in document order, so locating every value
     * stays linear in the file size. */
    size_t loc_off;
    int loc_line, loc_col;
} json_doc;

/* Steps 1-4 above. On failure the document holds nothing (json_close is still safe). */
nacre_result json_open(json_doc *d, const char *text, size_t len, const char *file, nacre_error *err);
void json_close(json_doc *d);

/* ---- locations and messages (json_loc.c) */
nacre_srcloc json_loc(json_doc *d, size_t off);
nacre_result json_error(json_doc *d, size_t off, const char *fmt, ...) NACRE_PRINTF(3, 4);
nacre_result json_oom(const json_doc *d);
/* n bytes of s for a message: control bytes as \xNN, long text cut at a UTF-8 boundary and
 * marked with "...". */
const char *json_show(const char *s, size_t n, char *buf, size_t cap);
/* One byte of input as a message names it: 'x', or byte 0xNN. */
const char *json_byte_desc(unsigned char ch, char buf[16]);

/* ---- the text (json_syntax.c) */
void json_blank_comments(char *s, size_t len);
nacre_result json_check_syntax(json_doc *d);
/* The 4 hex digits at s[p..] (bounded by len), or -1. */
long json_hex4(const unsigned char *s, size_t p, size_t len);

/* ---- tokens (json.c) */
json_kind json_kind_of(const json_doc *d, int i);
const char *json_kind_name(json_kind k); /* "an object", "a number", ... */
size_t json_off(const json_doc *d, int i); /* where the value starts: a string's opening quote */
int json_size(const json_doc *d, int i);   /* members of an object, elements of an array */
int json_skip(const json_doc *d, int i);   /* the token after i's whole subtree */
bool json_is_true(const json_doc *d, int i);
const char *json_raw(const json_doc *d, int i, char *buf, size_t cap); /* the text, shown */
char *json_decode(const json_doc *d, int i); /* a string with escapes decoded; malloc'd */

/* ---- typed values: type and range errors at the value (json.c) */
nacre_result json_number(json_doc *d, int i, double *out);
nacre_result json_number_in(json_doc *d, int i, const char *label, double lo, double hi, double *out);
nacre_result json_int(json_doc *d, int i, const char *label, int *out);
nacre_result json_string(json_doc *d, int i, char **out);
/* [r, g, b] (the caller has checked it is an array), each in [lo, hi]. */
nacre_result json_rgb(json_doc *d, int i, const char *label, double lo, double hi, double v[3]);

/* ---- object members, in document order (json.c) */
typedef struct json_members {
    int next; /* token index of the next key */
    int left; /* members not yet visited */
    unsigned seen;
    size_t seen_off[JSON_MAX_KEYS];
} json_members;

void json_members_begin(json_members *k, const json_doc *d, int obj);
/* The next member's key and value tokens; false after the last. */
bool json_members_next(json_members *k, const json_doc *d, int *key, int *val);
/* Records that key `slot` (< JSON_MAX_KEYS) was met at token `key`; a second time is an error
 * there naming `name` and the first. */
nacre_result json_members_once(json_members *k, json_doc *d, int slot, int key, const char *name);

#endif
