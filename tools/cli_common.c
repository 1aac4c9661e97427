#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("nacre: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int cli_parse_floats(const char *s, float *out, int max)
{
    int n = 0;
    const char *p = s;
    while (n < max) {
        char *end;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(v)) return 0;
        out[n++] = (float)v;
        if (*end == '\0') return n;
        if (*end != ',') return 0;
        p = end + 1;
    }
    return 0; /* more values than allowed */
}

bool cli_parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno == ERANGE || v < lo || v > hi) return false;
    *out = (int)v;
    return true;
}

bool cli_parse_size(const char *s, int *w, int *h)
{
    char buf[64];
    if (strlen(s) >= sizeof buf) return false;
    strcpy(buf, s);
    char *x = strchr(buf, 'x');
    if (!x) x = strchr(buf, 'X');
    if (!x) return false;
    *x = '\0';
    return cli_parse_int(buf, 1, 16384, w) && cli_parse_int(x + 1, 1, 16384, h);
}

void cli_log(void *user, nacre_log_level level, const char *msg)
{
    if (level == NACRE_LOG_VALIDATION_ERROR) fprintf(stderr, "nacre: validation error: %s\n", msg);
    else if (user) fprintf(stderr, "nacre: %s: %s\n", level == NACRE_LOG_WARNING ? "warning" : "info", msg);
}
