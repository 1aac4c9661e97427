/* json_loc.c - locations and messages for the strict JSON reader (see json.h): below both the
 * syntax pre-pass (json_syntax.c) and the token reader (json.c), which each report through it. */
#include "json.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

nacre_srcloc json_loc(json_doc *d, size_t off)
{
    if (off > d->len) off = d->len;
    if (off < d->loc_off) {
        d->loc_off = 0;
        d->loc_line = 1;
        d->loc_col = 1;
    }
    for (size_t i = d->loc_off; i < off; i++) {
        if (d->s[i] == '\n') {
            d->loc_line++;
            d->loc_col = 1;
        } else {
            d->loc_col++;
        }
    }
    d->loc_off = off;
    return (nacre_srcloc){d->loc_line, d->loc_col};
}

nacre_result json_error(json_doc *d, size_t off, const char *fmt, ...)
{
    char msg[800];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    nacre_srcloc l = json_loc(d, off);
    return NACRE_ERR(d->err, NACRE_ERROR_PARSE, "%s:%d:%d: %s", d->file, l.line, l.col, msg);
}

nacre_result json_oom(const json_doc *d)
{
    return NACRE_ERR(d->err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", d->file);
}

const char *json_show(const char *s, size_t n, char *buf, size_t cap)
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

const char *json_byte_desc(unsigned char ch, char buf[16])
{
    if (ch > 0x20 && ch < 0x7f) {
        snprintf(buf, 16, "'%c'", ch);
    } else {
        snprintf(buf, 16, "byte 0x%02x", ch);
    }
    return buf;
}
