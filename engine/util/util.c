/* The shared helpers of nacre/util.h. */
#include "nacre/util.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

double nacre_srgb_decode(double c) { return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4); }
double nacre_srgb_encode(double l) { return l <= 0.0031308 ? 12.92 * l : 1.055 * pow(l, 1.0 / 2.4) - 0.055; }

double nacre_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

static void set_err(char *err, size_t len, const char *fmt, ...)
{
    if (!err || !len) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, len, fmt, ap);
    va_end(ap);
}

bool nacre_temp_reserve(const char *path, const char *ext, char *tmp, size_t tmp_len, char *err, size_t err_len)
{
    const char *slash = strrchr(path, '/');
    int dir_len = slash ? (int)(slash - path + 1) : 0;
    const char *base = slash ? slash + 1 : path;
    bool has_ext = ext && *ext;
    int last_errno = 0;
    for (int n = 0; n < 100; n++) {
        int w = snprintf(tmp, tmp_len, "%.*s.%s.tmp%ld-%d%s%s", dir_len, path, base, (long)getpid(), n,
                         has_ext ? "." : "", has_ext ? ext : "");
        if (w < 0 || (size_t)w >= tmp_len) {
            set_err(err, err_len, "%s: path too long for a temporary file", path);
            return false;
        }
        /* 0666: the umask decides the final file's permissions, as for a plain create. */
        int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            close(fd);
            return true;
        }
        last_errno = errno;
        if (last_errno != EEXIST) break;
    }
    set_err(err, err_len, "%s: cannot create a temporary file in '%.*s': %s", path, dir_len ? dir_len : 1,
            dir_len ? path : ".", strerror(last_errno));
    return false;
}

bool nacre_temp_commit(const char *tmp, const char *path, char *err, size_t err_len)
{
    if (rename(tmp, path) == 0) return true;
    set_err(err, err_len, "%s: cannot replace the file: %s", path, strerror(errno));
    remove(tmp);
    return false;
}

bool nacre_atomic_open(nacre_atomic_file *a, const char *path, char *err, size_t err_len)
{
    memset(a, 0, sizeof *a);
    if (strlen(path) >= sizeof a->path) {
        set_err(err, err_len, "%s: path too long", path);
        return false;
    }
    if (!nacre_temp_reserve(path, NULL, a->tmp, sizeof a->tmp, err, err_len)) return false;
    memcpy(a->path, path, strlen(path) + 1);
    a->f = fopen(a->tmp, "wb");
    if (!a->f) {
        set_err(err, err_len, "%s: cannot write: %s", a->tmp, strerror(errno));
        remove(a->tmp);
        return false;
    }
    return true;
}

bool nacre_atomic_commit(nacre_atomic_file *a, char *err, size_t err_len)
{
    if (!a->f) return false;
    bool ok = fflush(a->f) == 0 && !ferror(a->f);
    int saved = errno;
    ok = (fclose(a->f) == 0) && ok;
    a->f = NULL;
    if (!ok) {
        set_err(err, err_len, "%s: write failed: %s", a->path, strerror(saved ? saved : EIO));
        remove(a->tmp);
        return false;
    }
    return nacre_temp_commit(a->tmp, a->path, err, err_len);
}

void nacre_atomic_abort(nacre_atomic_file *a)
{
    if (a->f) fclose(a->f);
    a->f = NULL;
    if (a->tmp[0]) remove(a->tmp);
}
