/* Internal: the one helper that records a run-time failure (after Mesa's vk_error). */
#ifndef NACRE_ERROR_INTERNAL_H
#define NACRE_ERROR_INTERNAL_H

#include "nacre/result.h"

#if defined(__GNUC__)
#define NACRE_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define NACRE_PRINTF(a, b)
#endif

/* Fills *err (when non-NULL) and returns code, so callers write `return NACRE_ERR(...)`. */
nacre_result nacre_error_set(nacre_error *err, nacre_result code, const char *file, int line,
                             const char *fmt, ...) NACRE_PRINTF(5, 6);

#define NACRE_ERR(err, code, ...) nacre_error_set((err), (code), __FILE__, __LINE__, __VA_ARGS__)

#endif
