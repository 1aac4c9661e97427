/* The viewer's terminal messages: progress on stdout (flushed, since tests wait for it), problems
 * on stderr. Each line goes out in one write, so other output cannot split it. */
#include <stdarg.h>
#include <stdio.h>

#include "console.h"

static void line(FILE *f, const char *prefix, const char *fmt, va_list ap)
{
    char text[8192]; /* longer than any path the viewer prints */
    vsnprintf(text, sizeof text, fmt, ap);
    fprintf(f, "%s%s\n", prefix, text);
    fflush(f);
}

void view_log(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    line(stdout, "nacre view: ", fmt, ap);
    va_end(ap);
}

void view_warn(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    line(stderr, "nacre: view: ", fmt, ap);
    va_end(ap);
}
