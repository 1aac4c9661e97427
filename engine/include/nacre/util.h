/* nacre/util.h - the few helpers every part of nacre and its tools share.
 *
 * One home for each, so none is written twice:
 * - the sRGB transfer function (IEC 61966-2-1), in double precision (the shaders never write
 *   it: base maps are sampled through sRGB formats, and images are encoded on the CPU);
 * - atomic file writes: a temporary file beside the target, renamed over it only when every
 *   byte is written, so a failed write never leaves a half-written or clobbered file;
 * - a monotonic clock in milliseconds.
 */
#ifndef NACRE_UTIL_H
#define NACRE_UTIL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* sRGB-encoded value -> linear, and back. Inputs outside [0,1] follow the same formulas. */
double nacre_srgb_decode(double c);
double nacre_srgb_encode(double l);

/* Milliseconds on a monotonic clock (an arbitrary origin). */
double nacre_now_ms(void);

/* Reserves a fresh, empty temporary file beside `path`: "dir/.name.tmp<pid>-<n>[.ext]" (the
 * extension kept, so writers that pick a format by name pick the same one; ext may be NULL or
 * ""). Created with O_EXCL, so concurrent writers never share one. Returns false with a message
 * in err (when err_len > 0) if none can be made or `tmp` is too small. */
bool nacre_temp_reserve(const char *path, const char *ext, char *tmp, size_t tmp_len, char *err,
                        size_t err_len);
/* Renames `tmp` over `path`; on failure removes `tmp` and returns false with a message. */
bool nacre_temp_commit(const char *tmp, const char *path, char *err, size_t err_len);

/* A stdio stream onto a reserved temporary file. */
typedef struct nacre_atomic_file {
    FILE *f;            /* write through this */
    char tmp[4200];
    char path[4096];
} nacre_atomic_file;

/* Opens a temporary beside `path` for writing ("w" or "wb" semantics: binary either way). */
bool nacre_atomic_open(nacre_atomic_file *a, const char *path, char *err, size_t err_len);
/* Flushes and closes the stream; renames the temporary over the target if every write
 * succeeded, else removes it. Returns true when the target now holds what was written. */
bool nacre_atomic_commit(nacre_atomic_file *a, char *err, size_t err_len);
/* Closes and removes the temporary; the target is untouched. */
void nacre_atomic_abort(nacre_atomic_file *a);

#ifdef __cplusplus
}
#endif
#endif
