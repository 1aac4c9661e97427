#include "error.h"

#include <stdarg.h>
#include <stdio.h>

nacre_result nacre_error_set(nacre_error *err, nacre_result code, const char *file, int line,
                             const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->code = code;
        err->src_file = file;
        err->src_line = line;
    }
    return code;
}

const char *nacre_result_name(nacre_result r)
{
    switch (r) {
    case NACRE_OK: return "ok";
    case NACRE_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case NACRE_ERROR_PARSE: return "parse error";
    case NACRE_ERROR_IO: return "i/o error";
    case NACRE_ERROR_VULKAN: return "vulkan error";
    case NACRE_ERROR_NO_DEVICE: return "no device";
    case NACRE_ERROR_OUT_OF_MEMORY: return "out of memory";
    case NACRE_ERROR_UNSUPPORTED: return "unsupported";
    case NACRE_ERROR_MESH: return "mesh error";
    }
    return "unknown error";
}
