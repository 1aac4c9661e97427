// The error formatter of io_err.h.
#include "io_err.h"

#include "nacre/util.h"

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

bool within_file_cap(unsigned long long bytes, char *why, size_t whylen)
{
    const unsigned long long cap = nacre_input_limits_get().file_bytes;
    if (bytes <= cap) return true;
    set_err(why, whylen,
            "the file is %llu bytes, over the cap on input files of %llu bytes (%.0f MiB; raise it with "
            "--max-input-bytes or NACRE_MAX_INPUT_BYTES)",
            bytes, cap, double(cap) / 1048576.0);
    return false;
}

} // namespace nacre_io
