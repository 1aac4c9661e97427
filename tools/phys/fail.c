/* The one way the phys helpers report an error. */
#include <stdarg.h>
#include <stdio.h>

#include "phys.h"

bool phys_fail(nacre_error *err, nacre_result code, const char *fmt, ...)
{
    if (!err) return false;
    err->code = code;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    err->src_file = __FILE__;
    err->src_line = __LINE__;
    return false;
}
