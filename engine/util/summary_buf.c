/* summary_buf.c - the summaries' buffer (summary_buf.h). */
#include "summary_buf.h"

#include <limits.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>

void nacre_sb_printf(nacre_sbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    bool room = b->buf && b->pos < b->cap;
    int n = vsnprintf(room ? b->buf + b->pos : NULL, room ? b->cap - b->pos : 0, fmt, ap);
    va_end(ap);
    if (n > 0) b->pos += (size_t)n;
}

int nacre_sb_length(const nacre_sbuf *b) { return b->pos > INT_MAX ? INT_MAX : (int)b->pos; }
