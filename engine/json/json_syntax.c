/* json_syntax.c - the text of a JSON document before it is tokenized: comments blanked, then a
 * strict syntax check that reports the first error at its byte (see json.h). */
#include <stdbool.h>
#include <stddef.h>
#include <string.h>

#include "json.h"

/* ---------------------------------------------------------------- comments */

/* Blanks // and block comments (and a UTF-8 byte-order mark) to spaces, outside strings.
 * An unterminated block comment is left as it is: the syntax check then meets its "/" and
 * reports it there, after any earlier error. Strings also end at a raw newline here, as the
 * syntax check stops at one too, so the two agree on what is a string up to the first error. */
void json_blank_comments(char *s, size_t len)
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
long json_hex4(const unsigned char *s, size_t p, size_t len)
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
static nacre_result check_string(json_doc *c, size_t p, size_t *end)
{
    const unsigned char *s = (const unsigned char *)c->s;
    size_t start = p++;
    char d[16];
    for (;;) {
        if (p >= c->len) {
            nacre_srcloc l = json_loc(c, start);
            return json_error(c, c->len, "unexpected end of file (the string at %d:%d is not closed)",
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
            if (e != 'u') return json_error(c, p, "invalid escape: backslash followed by %s", json_byte_desc(e, d));
            long cp = json_hex4(s, p + 2, c->len);
            if (cp < 0) return json_error(c, p, "invalid \\u escape (expected 4 hex digits)");
            if (cp == 0) return json_error(c, p, "\\u0000 is not allowed in strings");
            if (cp >= 0xDC00 && cp <= 0xDFFF)
                return json_error(c, p, "invalid \\u escape: unpaired surrogate");
            if (cp >= 0xD800 && cp <= 0xDBFF) {
                long lo = (p + 7 < c->len && s[p + 6] == '\\' && s[p + 7] == 'u')
                              ? json_hex4(s, p + 8, c->len)
                              : -1;
                if (lo < 0xDC00 || lo > 0xDFFF)
                    return json_error(c, p, "invalid \\u escape: unpaired surrogate");
                p += 12;
            } else {
                p += 6;
            }
            continue;
        }
        if (ch == '\n') return json_error(c, p, "newline in string (missing closing quote?)");
        if (ch < 0x20) return json_error(c, p, "control character 0x%02x in string", ch);
        size_t n = utf8_len(s + p, c->len - p);
        if (n == 0) return json_error(c, p, "invalid UTF-8 in string (byte 0x%02x)", ch);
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
static nacre_result check_word(json_doc *c, size_t p, size_t *end)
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
    return json_error(c, p, "invalid %s \"%s\"%s", numeric ? "number" : "literal",
                      json_show(s + p, n, buf, sizeof buf),
                      nonfinite ? " (JSON has no NaN or Infinity)" : "");
}

nacre_result json_check_syntax(json_doc *c)
{
    const unsigned char *s = (const unsigned char *)c->s;
    size_t p = 0;
    unsigned char stack[JSON_MAX_NESTING];
    size_t open_at[JSON_MAX_NESTING];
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
            if (p + 1 < c->len && s[p + 1] == '*') return json_error(c, p, "unterminated block comment");
            return json_error(c, p, "unexpected '/' (comments are // ... or /* ... */)");
        }
        if (ch == '\'' && st != S_COLON && st != S_AFTER && st != S_DONE)
            return json_error(c, p, "strings must be in double quotes, not single quotes");

        bool closes = false; /* a '}' or ']' that closes the innermost container */
        switch (st) {
        case S_DONE:
            return json_error(c, p, "trailing characters after the top-level value");
        case S_COLON:
            if (ch != ':') return json_error(c, p, "expected ':' after the key, got %s", json_byte_desc(ch, d));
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
                return json_error(c, p, "expected ',' or '%c', got %s", close, json_byte_desc(ch, d));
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
                return json_error(c, p, "expected a key string or '}', got %s", json_byte_desc(ch, d));
            return json_error(c, p, "expected a key string, got %s%s", json_byte_desc(ch, d),
                              ch == '}' ? " (trailing comma?)" : "");
        case S_VALUE:
        case S_VALUE_OR_CLOSE:
            if (ch == ']' && st == S_VALUE_OR_CLOSE) {
                closes = true;
                break;
            }
            if (ch == '{' || ch == '[') {
                if (depth == JSON_MAX_NESTING)
                    return json_error(c, p, "nesting too deep (the limit is %d levels)", JSON_MAX_NESTING);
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
                return json_error(c, p, "expected a value, got %s%s", json_byte_desc(ch, d),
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
        nacre_srcloc l = json_loc(c, open_at[depth - 1]);
        return json_error(c, c->len, "unexpected end of file (the '%c' at %d:%d is not closed)",
                          stack[depth - 1], l.line, l.col);
    }
    return json_error(c, c->len, "unexpected end of file");
}
