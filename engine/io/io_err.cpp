// The error formatter of io_err.h.
#include "io_err.h"

#include <cstdarg>
#include <cstdio>

namespace nacre_io {

void set_err(char *err, size_t errlen, const char *fmt, ...)
{
    if (!err || errlen == 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

} // namespace nacre_io
