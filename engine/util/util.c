/* The shared helpers of nacre/util.h. */
#define _POSIX_C_SOURCE 200809L

#include "nacre/util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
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

/* ---------------------------------------------------------------- live temporaries
 * Every reserved temporary is listed until it is renamed or removed, so an interrupt can
 * remove them: the handler reads the table without locks (a slot's name is complete before its
 * flag is set), reservations and releases take the mutex. */

enum { TEMP_SLOTS = 32, TEMP_NAME_MAX = 4200 };
static struct {
    volatile sig_atomic_t used;
    char name[TEMP_NAME_MAX];
} temp_slots[TEMP_SLOTS];
static pthread_mutex_t temp_lock = PTHREAD_MUTEX_INITIALIZER;

static void temp_track(const char *tmp)
{
    if (strlen(tmp) >= TEMP_NAME_MAX) return;
    pthread_mutex_lock(&temp_lock);
    for (int i = 0; i < TEMP_SLOTS; i++) {
        if (temp_slots[i].used) continue;
        memcpy(temp_slots[i].name, tmp, strlen(tmp) + 1);
        temp_slots[i].used = 1;
        break;
    }
    pthread_mutex_unlock(&temp_lock);
}

static void temp_untrack(const char *tmp)
{
    pthread_mutex_lock(&temp_lock);
    for (int i = 0; i < TEMP_SLOTS; i++) {
        if (temp_slots[i].used && !strcmp(temp_slots[i].name, tmp)) {
            temp_slots[i].used = 0;
            break;
        }
    }
    pthread_mutex_unlock(&temp_lock);
}

int nacre_temp_remove_all(void)
{
    int n = 0;
    for (int i = 0; i < TEMP_SLOTS; i++) /* async-signal-safe: unlink only */
        if (temp_slots[i].used && unlink(temp_slots[i].name) == 0) n++;
    return n;
}

void nacre_temp_discard(const char *tmp)
{
    if (!tmp || !*tmp) return;
    unlink(tmp);
    temp_untrack(tmp);
}

/* ---------------------------------------------------------------- stale temporaries */

/* The writer's pid when `name` is one of our temporaries (".base.tmp<pid>-<n>[.ext]"), else 0. */
static long temp_owner(const char *name)
{
    if (name[0] != '.') return 0;
    for (const char *p = strstr(name + 1, ".tmp"); p; p = strstr(p + 1, ".tmp")) {
        const char *q = p + 4;
        char *end;
        errno = 0;
        long pid = strtol(q, &end, 10);
        if (end == q || *end != '-' || pid <= 0 || errno) continue;
        q = end + 1;
        strtol(q, &end, 10);
        if (end == q || (*end && *end != '.')) continue;
        if (*end == '.' && strstr(end, ".tmp")) continue; /* a later ".tmp" is the real one */
        return pid;
    }
    return 0;
}

/* Removes the temporaries of dead writers in `dir` ("" is "."), once per directory per process
 * (the last few directories are remembered): a run killed outright leaves its temporary, and the
 * pid in the name means no other run would ever reuse it. */
static void sweep_stale(const char *dir, int dir_len)
{
    enum { REMEMBERED = 8 };
    static char seen[REMEMBERED][512]; /* "+dir": an empty slot never matches */
    static int next;
    char key[512];
    if (snprintf(key, sizeof key, "+%.*s", dir_len, dir) >= (int)sizeof key) return;
    pthread_mutex_lock(&temp_lock);
    bool done = false;
    for (int i = 0; i < REMEMBERED && !done; i++) done = !strcmp(seen[i], key);
    if (!done) {
        memcpy(seen[next], key, strlen(key) + 1);
        next = (next + 1) % REMEMBERED;
    }
    pthread_mutex_unlock(&temp_lock);
    if (done) return;
    char path[4200];
    snprintf(path, sizeof path, "%.*s", dir_len, dir_len ? dir : ".");
    DIR *d = opendir(path);
    if (!d) return;
    long self = (long)getpid();
    for (struct dirent *e; (e = readdir(d));) {
        long pid = temp_owner(e->d_name);
        if (!pid || pid == self || pid > INT32_MAX) continue;
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue; /* alive, or not ours to judge */
        snprintf(path, sizeof path, "%.*s%s", dir_len, dir, e->d_name);
        struct stat st;
        if (lstat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == geteuid()) unlink(path);
    }
    closedir(d);
}

/* ---------------------------------------------------------------- reserve and commit */

bool nacre_temp_reserve(const char *path, const char *ext, char *tmp, size_t tmp_len, char *err, size_t err_len)
{
    const char *slash = strrchr(path, '/');
    int dir_len = slash ? (int)(slash - path + 1) : 0;
    const char *base = slash ? slash + 1 : path;
    bool has_ext = ext && *ext;
    sweep_stale(path, dir_len);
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
            temp_track(tmp);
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
    if (rename(tmp, path) == 0) {
        temp_untrack(tmp);
        return true;
    }
    set_err(err, err_len, "%s: cannot replace the file: %s", path, strerror(errno));
    nacre_temp_discard(tmp);
    return false;
}

/* ---------------------------------------------------------------- checked writes */

/* The test seam, NACRE_FAULT_WRITE: "ENOSPC" (or "EIO") makes every checked write fail so;
 * "ENOSPC@N" writes the first N bytes of each file and then finds the disk full; "PAUSE@N"
 * writes N bytes and waits a minute (an interrupt test's window, the temporary in place). A
 * ":NAME" suffix limits it to the files whose path holds NAME ("PAUSE@0:bench.csv"). */
enum { FAULT_PAUSE = -1 };
static int write_fault(const char *path, size_t *allowed)
{
    const char *f = getenv("NACRE_FAULT_WRITE");
    *allowed = 0;
    if (!f || !*f) return 0;
    const char *only = strchr(f, ':'); /* ":NAME": only files whose path holds NAME */
    if (only && !strstr(path, only + 1)) return 0;
    const char *at = strchr(f, '@');
    if (at) *allowed = (size_t)strtoull(at + 1, NULL, 10);
    return !strncmp(f, "PAUSE", 5) ? FAULT_PAUSE : !strncmp(f, "EIO", 3) ? EIO : ENOSPC;
}

/* All of data to fd, or false with errno set (a write that makes no progress is ENOSPC). */
static bool write_all(int fd, const char *path, const unsigned char *data, size_t len, size_t *written)
{
    size_t allowed;
    int fault = write_fault(path, &allowed);
    *written = 0;
    while (*written < len) {
        size_t want = len - *written;
        if (fault && *written >= allowed) {
            if (fault != FAULT_PAUSE) {
                errno = fault;
                return false;
            }
            struct timespec minute = {60, 0};
            while (nanosleep(&minute, &minute) != 0 && errno == EINTR) {}
            fault = 0;
        }
        if (fault && want > allowed - *written) want = allowed - *written;
        ssize_t got = write(fd, data + *written, want);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) return false;
        if (got == 0) {
            errno = ENOSPC;
            return false;
        }
        *written += (size_t)got;
    }
    return true;
}

bool nacre_write_file_atomic(const char *path, const char *ext, const void *data, size_t len, char *err,
                             size_t err_len)
{
    char tmp[TEMP_NAME_MAX];
    if (!path || !*path) {
        set_err(err, err_len, "no output path given");
        return false;
    }
    if (!nacre_temp_reserve(path, ext, tmp, sizeof tmp, err, err_len)) return false;
    int fd = open(tmp, O_WRONLY | O_TRUNC | O_CLOEXEC);
    size_t written = 0;
    struct stat st;
    const char *step = "cannot write";
    bool ok = fd >= 0;
    if (ok && !(ok = write_all(fd, path, data, len, &written))) step = "write failed";
    /* fsync: a file system that allocates late (NFS, quotas) reports a full disk only here. */
    if (ok && !(ok = fsync(fd) == 0 || errno == EINVAL)) step = "write failed (sync)";
    if (ok && !(ok = fstat(fd, &st) == 0 && (size_t)st.st_size == len)) {
        step = "write failed (the file is short)";
        if (!errno) errno = EIO;
    }
    int saved = errno;
    if (fd >= 0 && close(fd) != 0 && ok) {
        ok = false;
        step = "write failed (close)";
        saved = errno;
    }
    if (!ok) {
        set_err(err, err_len, "%s: %s: %s (%zu of %zu bytes written; the file is left as it was)", path, step,
                strerror(saved ? saved : EIO), written, len);
        nacre_temp_discard(tmp);
        return false;
    }
    return nacre_temp_commit(tmp, path, err, err_len);
}

/* ---------------------------------------------------------------- a stream onto a checked write */

bool nacre_atomic_open(nacre_atomic_file *a, const char *path, char *err, size_t err_len)
{
    memset(a, 0, sizeof *a);
    if (strlen(path) >= sizeof a->path) {
        set_err(err, err_len, "%s: path too long", path);
        return false;
    }
    memcpy(a->path, path, strlen(path) + 1);
    /* Into memory: the file is written in one checked write at commit, so a full disk or an
     * interrupt can never leave a torn file or a stray temporary while the caller formats. */
    a->f = open_memstream(&a->buf, &a->len);
    if (!a->f) {
        set_err(err, err_len, "%s: out of memory", path);
        return false;
    }
    return true;
}

bool nacre_atomic_commit(nacre_atomic_file *a, char *err, size_t err_len)
{
    if (!a->f) return false;
    bool ok = fflush(a->f) == 0 && !ferror(a->f);
    ok = (fclose(a->f) == 0) && ok;
    a->f = NULL;
    if (!ok) set_err(err, err_len, "%s: out of memory while formatting", a->path);
    ok = ok && nacre_write_file_atomic(a->path, NULL, a->buf, a->len, err, err_len);
    free(a->buf);
    a->buf = NULL;
    return ok;
}

void nacre_atomic_abort(nacre_atomic_file *a)
{
    if (a->f) fclose(a->f);
    a->f = NULL;
    free(a->buf);
    a->buf = NULL;
}

/* ---------------------------------------------------------------- interrupts */

static const char *interrupt_prog = "nacre";
static char kept_lines[2][1024];
static volatile sig_atomic_t kept_which = -1;

void nacre_interrupt_set_kept(const char *what)
{
    /* Two buffers: the handler reads the one published last, never the one being written. */
    int w = kept_which == 0 ? 1 : 0;
    snprintf(kept_lines[w], sizeof kept_lines[w], "%s", what && *what ? what : "nothing written");
    kept_which = w;
}

static size_t put(char *b, size_t n, size_t cap, const char *s)
{
    while (*s && n + 1 < cap) b[n++] = *s++;
    return n;
}

static void on_interrupt(int sig)
{
    int removed = nacre_temp_remove_all();
    char line[1400], num[16];
    size_t n = 0;
    n = put(line, n, sizeof line, interrupt_prog);
    n = put(line, n, sizeof line, sig == SIGINT ? ": interrupted by SIGINT; " : ": interrupted by SIGTERM; ");
    if (removed) {
        int k = 0;
        char rev[16];
        for (int v = removed; v && k < 15; v /= 10) rev[k++] = (char)('0' + v % 10);
        for (int i = 0; i < k; i++) num[i] = rev[k - 1 - i];
        num[k] = '\0';
        n = put(line, n, sizeof line, "removed ");
        n = put(line, n, sizeof line, num);
        n = put(line, n, sizeof line, removed == 1 ? " temporary file; " : " temporary files; ");
    }
    n = put(line, n, sizeof line, "kept: ");
    n = put(line, n, sizeof line, kept_which >= 0 ? kept_lines[kept_which] : "nothing written");
    line[n++] = '\n';
    ssize_t ignored = write(STDERR_FILENO, line, n);
    (void)ignored;
    _exit(128 + sig);
}

void nacre_interrupt_install(const char *prog)
{
    if (prog && *prog) interrupt_prog = prog;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);
    sigaddset(&sa.sa_mask, SIGTERM);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* ---------------------------------------------------------------- input caps */

static nacre_input_limits limits_set;

bool nacre_parse_bytes(const char *s, unsigned long long *out)
{
    if (!s || *s < '0' || *s > '9') return false;
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    int shift = 0;
    if (*end == 'K' || *end == 'k') shift = 10;
    else if (*end == 'M' || *end == 'm') shift = 20;
    else if (*end == 'G' || *end == 'g') shift = 30;
    if (shift) end++;
    if (errno || *end || v == 0 || v > (~0ull >> shift)) return false;
    *out = v << shift;
    return true;
}

static unsigned long long limit_of(unsigned long long set, const char *env, unsigned long long def)
{
    unsigned long long v;
    if (set) return set;
    return nacre_parse_bytes(getenv(env), &v) ? v : def;
}

void nacre_set_input_limits(const nacre_input_limits *l)
{
    limits_set = l ? *l : (nacre_input_limits){0, 0};
}

nacre_input_limits nacre_input_limits_get(void)
{
    return (nacre_input_limits){
        limit_of(limits_set.file_bytes, "NACRE_MAX_INPUT_BYTES", NACRE_DEFAULT_MAX_INPUT_BYTES),
        limit_of(limits_set.decoded_bytes, "NACRE_MAX_DECODED_BYTES", NACRE_DEFAULT_MAX_DECODED_BYTES)};
}

bool nacre_mat4_invert(const double a[16], double o[16])
{
    double inv[16];
    inv[0] = a[5] * a[10] * a[15] - a[5] * a[11] * a[14] - a[9] * a[6] * a[15] + a[9] * a[7] * a[14] + a[13] * a[6] * a[11] - a[13] * a[7] * a[10];
    inv[4] = -a[4] * a[10] * a[15] + a[4] * a[11] * a[14] + a[8] * a[6] * a[15] - a[8] * a[7] * a[14] - a[12] * a[6] * a[11] + a[12] * a[7] * a[10];
    inv[8] = a[4] * a[9] * a[15] - a[4] * a[11] * a[13] - a[8] * a[5] * a[15] + a[8] * a[7] * a[13] + a[12] * a[5] * a[11] - a[12] * a[7] * a[9];
    inv[12] = -a[4] * a[9] * a[14] + a[4] * a[10] * a[13] + a[8] * a[5] * a[14] - a[8] * a[6] * a[13] - a[12] * a[5] * a[10] + a[12] * a[6] * a[9];
    inv[1] = -a[1] * a[10] * a[15] + a[1] * a[11] * a[14] + a[9] * a[2] * a[15] - a[9] * a[3] * a[14] - a[13] * a[2] * a[11] + a[13] * a[3] * a[10];
    inv[5] = a[0] * a[10] * a[15] - a[0] * a[11] * a[14] - a[8] * a[2] * a[15] + a[8] * a[3] * a[14] + a[12] * a[2] * a[11] - a[12] * a[3] * a[10];
    inv[9] = -a[0] * a[9] * a[15] + a[0] * a[11] * a[13] + a[8] * a[1] * a[15] - a[8] * a[3] * a[13] - a[12] * a[1] * a[11] + a[12] * a[3] * a[9];
    inv[13] = a[0] * a[9] * a[14] - a[0] * a[10] * a[13] - a[8] * a[1] * a[14] + a[8] * a[2] * a[13] + a[12] * a[1] * a[10] - a[12] * a[2] * a[9];
    inv[2] = a[1] * a[6] * a[15] - a[1] * a[7] * a[14] - a[5] * a[2] * a[15] + a[5] * a[3] * a[14] + a[13] * a[2] * a[7] - a[13] * a[3] * a[6];
    inv[6] = -a[0] * a[6] * a[15] + a[0] * a[7] * a[14] + a[4] * a[2] * a[15] - a[4] * a[3] * a[14] - a[12] * a[2] * a[7] + a[12] * a[3] * a[6];
    inv[10] = a[0] * a[5] * a[15] - a[0] * a[7] * a[13] - a[4] * a[1] * a[15] + a[4] * a[3] * a[13] + a[12] * a[1] * a[7] - a[12] * a[3] * a[5];
    inv[14] = -a[0] * a[5] * a[14] + a[0] * a[6] * a[13] + a[4] * a[1] * a[14] - a[4] * a[2] * a[13] - a[12] * a[1] * a[6] + a[12] * a[2] * a[5];
    inv[3] = -a[1] * a[6] * a[11] + a[1] * a[7] * a[10] + a[5] * a[2] * a[11] - a[5] * a[3] * a[10] - a[9] * a[2] * a[7] + a[9] * a[3] * a[6];
    inv[7] = a[0] * a[6] * a[11] - a[0] * a[7] * a[10] - a[4] * a[2] * a[11] + a[4] * a[3] * a[10] + a[8] * a[2] * a[7] - a[8] * a[3] * a[6];
    inv[11] = -a[0] * a[5] * a[11] + a[0] * a[7] * a[9] + a[4] * a[1] * a[11] - a[4] * a[3] * a[9] - a[8] * a[1] * a[7] + a[8] * a[3] * a[5];
    inv[15] = a[0] * a[5] * a[10] - a[0] * a[6] * a[9] - a[4] * a[1] * a[10] + a[4] * a[2] * a[9] + a[8] * a[1] * a[6] - a[8] * a[2] * a[5];
    double det = a[0] * inv[0] + a[1] * inv[4] + a[2] * inv[8] + a[3] * inv[12];
    if (!(fabs(det) > 0) || !isfinite(det)) return false;
    for (int i = 0; i < 16; i++) o[i] = inv[i] / det;
    return true;
}
