/* summary_buf.h - internal: the snprintf-like buffer the summaries (`nacre check`) are written
 * into: it counts what would have been written, so callers can size a buffer with len 0. */
#ifndef NACRE_SUMMARY_BUF_H
#define NACRE_SUMMARY_BUF_H

#include <stddef.h>

#include "error.h"

typedef struct nacre_sbuf {
    char *buf;
    size_t cap, pos; /* pos counts what would have been written, like snprintf */
} nacre_sbuf;

void nacre_sb_printf(nacre_sbuf *b, const char *fmt, ...) NACRE_PRINTF(2, 3);
/* What a summary function returns: pos, at most INT_MAX. */
int nacre_sb_length(const nacre_sbuf *b);

#endif
