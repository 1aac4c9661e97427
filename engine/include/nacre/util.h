/* nacre/util.h - the few helpers every part of nacre and its tools share.
 *
 * One home for each, so none is written twice:
 * - the sRGB transfer function (IEC 61966-2-1), in double precision (the shaders never write
 *   it: base maps are sampled through sRGB formats, and images are encoded on the CPU);
 * - atomic file writes: a temporary file beside the target, renamed over it only when every
 *   byte is written (each write, the fsync, the close and the file's size checked), so a
 *   failed write never leaves a half-written or clobbered file; live temporaries are listed, so
 *   an interrupt removes them, and those of dead processes are removed at the next write into
 *   their directory;
 * - interrupts: SIGINT and SIGTERM remove the temporaries and say what was kept;
 * - the caps on what is read: input file sizes and decoded pixels;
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
/* The inverse of the column-major 4x4 a into o (cofactors); false when singular. */
bool nacre_mat4_invert(const double a[16], double o[16]);

/* Reserves a fresh, empty temporary file beside `path`: "dir/.name.tmp<pid>-<n>[.ext]" (the
 * extension kept, so writers that pick a format by name pick the same one; ext may be NULL or
 * ""). Created with O_EXCL, so concurrent writers never share one. First removes, once per
 * directory per process, the temporaries there whose pid is no longer alive. The temporary is
 * listed for nacre_temp_remove_all until it is committed or discarded. Returns false with a
 * message in err (when err_len > 0) if none can be made or `tmp` is too small. */
bool nacre_temp_reserve(const char *path, const char *ext, char *tmp, size_t tmp_len, char *err,
                        size_t err_len);
/* Renames `tmp` over `path`; on failure removes `tmp` and returns false with a message. */
bool nacre_temp_commit(const char *tmp, const char *path, char *err, size_t err_len);
/* Removes a reserved temporary that is not wanted (and stops listing it). */
void nacre_temp_discard(const char *tmp);
/* Removes every listed temporary of this process; async-signal-safe. Returns how many. */
int nacre_temp_remove_all(void);

/* Writes len bytes to `path` atomically: a temporary (with extension ext, may be NULL), every
 * write checked, fsync, close, its size checked, then renamed over `path`. On failure `path`
 * is untouched and err says why ("path: write failed: No space left on device (n of m bytes
 * written; ...)"). The test seam NACRE_FAULT_WRITE=ENOSPC (or EIO; "ENOSPC@N": after N bytes;
 * "PAUSE@N" waits a minute there; ":NAME": only paths holding NAME)
 * makes every such write fail. */
bool nacre_write_file_atomic(const char *path, const char *ext, const void *data, size_t len, char *err,
                             size_t err_len);

/* SIGINT and SIGTERM: the listed temporaries removed, one line on stderr ("prog: interrupted
 * by SIGINT; removed N temporary files; kept: ..."), exit 130 or 143. Installed by the command
 * line tool at start; `prog` must outlive the process. */
void nacre_interrupt_install(const char *prog);
/* What an interrupt now would keep, for that line ("out.png as it was", "12 of 40 points in
 * dir/"); copied; NULL or "" says "nothing written". Not for use from a signal handler. */
void nacre_interrupt_set_kept(const char *what);

/* A stdio stream whose bytes go to `path` through nacre_write_file_atomic at commit. */
typedef struct nacre_atomic_file {
    FILE *f;            /* write through this (a memory stream) */
    char *buf;
    size_t len;
    char path[4096];
} nacre_atomic_file;

/* Opens a stream for `path` ("w" or "wb" semantics: binary either way). */
bool nacre_atomic_open(nacre_atomic_file *a, const char *path, char *err, size_t err_len);
/* Closes the stream and writes what it holds with nacre_write_file_atomic. Returns true when
 * the target now holds what was written; else it is untouched. */
bool nacre_atomic_commit(nacre_atomic_file *a, char *err, size_t err_len);
/* Drops what was written; the target is untouched. */
void nacre_atomic_abort(nacre_atomic_file *a);

/* Caps on what nacre reads (docs/stability.md), each refused at once with a message that
 * names the cap and how to raise it. file_bytes: a texture, glTF or embedded image file's size.
 * decoded_bytes: an image's pixels as nacre holds them (width x height x 4 floats), checked on
 * the header before any pixel is decoded, so a small file claiming a huge image (a
 * decompression bomb) costs nothing. */
#define NACRE_DEFAULT_MAX_INPUT_BYTES (512ull << 20)  /* 512 MiB */
#define NACRE_DEFAULT_MAX_DECODED_BYTES (1ull << 30)  /* 1 GiB: an 8192 x 8192 RGBA image */
typedef struct nacre_input_limits {
    unsigned long long file_bytes, decoded_bytes;
} nacre_input_limits;
/* Sets the caps for the process; a 0 field (or l NULL) takes the environment's,
 * NACRE_MAX_INPUT_BYTES and NACRE_MAX_DECODED_BYTES, else the default. Set before loading. */
void nacre_set_input_limits(const nacre_input_limits *l);
nacre_input_limits nacre_input_limits_get(void);
/* "1048576", "512K", "64M", "2G" (powers of 1024) -> bytes; false on anything else or 0. */
bool nacre_parse_bytes(const char *s, unsigned long long *out);

#ifdef __cplusplus
}
#endif
#endif
