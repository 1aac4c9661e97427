/* text_file.c - a JSON file read whole and paths relative to it (text_file.h), for material and
 * scene files. */
#define _POSIX_C_SOURCE 200809L

#include "text_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
#include "json.h"

nacre_result nacre_read_text(const char *path, char **out, size_t *out_len, nacre_error *err)
{
    *out = NULL;
    *out_len = 0;
    char why[256];
    /* O_NONBLOCK: a FIFO opens at once (and is refused below) instead of waiting for a writer. */
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0) {
        int e = errno;
        if (fd >= 0) close(fd);
        if (strerror_r(e, why, sizeof why)) snprintf(why, sizeof why, "error %d", e);
        return NACRE_ERR(err, NACRE_ERROR_IO, "%s: cannot read: %s", path, why);
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        if (!S_ISDIR(st.st_mode)) snprintf(why, sizeof why, "not a regular file");
        else if (strerror_r(EISDIR, why, sizeof why)) snprintf(why, sizeof why, "is a directory");
        return NACRE_ERR(err, NACRE_ERROR_IO, "%s: cannot read: %s", path, why);
    }
    if ((uintmax_t)st.st_size > JSON_MAX_BYTES) {
        close(fd);
        return NACRE_ERR(err, NACRE_ERROR_PARSE,
                         "%s:1:1: file too large: %jd bytes (the limit is 16 MiB)", path,
                         (intmax_t)st.st_size);
    }

    /* Read to the end rather than trusting st_size; one byte past the limit tells "too big". */
    size_t cap = (size_t)st.st_size + 1, len = 0;
    char *buf = malloc(cap);
    int read_errno = 0;
    while (buf) {
        if (len == cap) {
            size_t ncap = cap * 2 > JSON_MAX_BYTES + 1 ? JSON_MAX_BYTES + 1 : cap * 2;
            if (ncap == cap) break;
            char *nb = realloc(buf, ncap);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap = ncap;
        }
        ssize_t got = read(fd, buf + len, cap - len);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) read_errno = errno;
        if (got <= 0) break;
        len += (size_t)got;
    }
    close(fd);
    if (!buf) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", path);
    if (read_errno) {
        free(buf);
        if (strerror_r(read_errno, why, sizeof why)) snprintf(why, sizeof why, "error %d", read_errno);
        return NACRE_ERR(err, NACRE_ERROR_IO, "%s: cannot read: %s", path, why);
    }
    if (len > JSON_MAX_BYTES) {
        free(buf);
        return NACRE_ERR(err, NACRE_ERROR_PARSE,
                         "%s:1:1: file too large: more than %zu bytes (the limit is 16 MiB)", path,
                         JSON_MAX_BYTES);
    }

    *out = buf;
    *out_len = len;
    return NACRE_OK;
}

nacre_result nacre_load_text(const char *path, nacre_text_parse_fn parse, void *out, char **path_copy,
                             nacre_error *err)
{
    *path_copy = NULL;
    char *buf = NULL;
    size_t len = 0;
    nacre_result r = nacre_read_text(path, &buf, &len, err);
    if (r) return r;
    bool oom;
    char *dir = nacre_dir_part(path, &oom);
    char *copy = oom ? NULL : strdup(path);
    if (!copy) r = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", path);
    else r = parse(buf, len, path, dir, out, err);
    free(buf);
    free(dir);
    if (r) free(copy);
    else *path_copy = copy;
    return r;
}

char *nacre_resolve_path(const char *base_dir, const char *rel)
{
    if (rel[0] == '/' || !base_dir || !*base_dir) return strdup(rel);
    size_t a = strlen(base_dir), b = strlen(rel);
    bool slash = base_dir[a - 1] != '/';
    char *p = malloc(a + slash + b + 1);
    if (!p) return NULL;
    memcpy(p, base_dir, a);
    if (slash) p[a] = '/';
    memcpy(p + a + slash, rel, b + 1);
    return p;
}

char *nacre_dir_part(const char *path, bool *oom)
{
    *oom = false;
    const char *slash = strrchr(path, '/');
    if (!slash) return NULL;
    char *dir = strndup(path, slash == path ? 1 : (size_t)(slash - path));
    *oom = !dir;
    return dir;
}
