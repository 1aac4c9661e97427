/* Blender as a child process: found on $PATH (or named), run headless on the phys script, its
 * output read line by line for the script's reports and kept for error messages. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "phys.h"

enum { TAIL_LINES = 12, LINE_MAX_CHARS = 400 };

static bool executable(const char *path) { return access(path, X_OK) == 0; }

bool phys_blender_find(const char *given, char *out, size_t len, nacre_error *err)
{
    if (!given) given = getenv("NACRE_BLENDER");
    if (given && *given) {
        if (!executable(given)) {
            return phys_fail(err, NACRE_ERROR_IO, "Blender \"%s\" (--blender or NACRE_BLENDER) is not an executable",
                             given);
        }
        snprintf(out, len, "%s", given);
        return true;
    }
    const char *path = getenv("PATH");
    for (const char *p = path ? path : ""; *p;) {
        const char *colon = strchr(p, ':');
        size_t n = colon ? (size_t)(colon - p) : strlen(p);
        if (n > 0 && (size_t)snprintf(out, len, "%.*s/blender", (int)n, p) < len && executable(out)) return true;
        p += n + (colon ? 1 : 0);
    }
    return phys_fail(err, NACRE_ERROR_IO,
                     "Blender not found: no \"blender\" on PATH. nacre phys renders with Blender's Cycles: install it "
                     "(Debian: apt-get install blender; tools/setup.sh does), or name it with --blender FILE or "
                     "NACRE_BLENDER");
}

typedef struct tail {
    char lines[TAIL_LINES][LINE_MAX_CHARS];
    int next, count;
} tail;

static void tail_add(tail *t, const char *line)
{
    snprintf(t->lines[t->next], LINE_MAX_CHARS, "%s", line);
    t->next = (t->next + 1) % TAIL_LINES;
    if (t->count < TAIL_LINES) ++t->count;
}

static void tail_quote(const tail *t, char *buf, size_t len)
{
    size_t used = strlen(buf);
    for (int i = 0; i < t->count && used < len; ++i) {
        const char *l = t->lines[(t->next - t->count + i + TAIL_LINES) % TAIL_LINES];
        used += (size_t)snprintf(buf + used, len - used, "\n  | %s", l);
    }
}

/* A line of the script's own: "nacre-phys: WORD SAMPLES CHANGE SECONDS". */
static bool report(const char *line, const char *word, int *samples, double *change, double *seconds)
{
    char fmt[64];
    snprintf(fmt, sizeof fmt, "nacre-phys: %s %%d %%lf %%lf", word);
    return sscanf(line, fmt, samples, change, seconds) == 3;
}

bool phys_blender_run(const char *blender, const char *script, const char *scene_path, const char *out_path,
                      phys_progress_fn progress, void *user, int *samples, double *change, double *seconds,
                      nacre_error *err)
{
    int fd[2];
    if (pipe(fd) != 0) return phys_fail(err, NACRE_ERROR_IO, "pipe: %s", strerror(errno));
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        close(fd[0]), close(fd[1]);
        return phys_fail(err, NACRE_ERROR_IO, "fork: %s", strerror(errno));
    }
    if (pid == 0) {
#ifdef __linux__
        /* Blender dies with nacre: a run interrupted (its handler _exits) or killed outright leaves no
         * render burning the cores. The check after it covers a parent gone before the call. */
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(127);
#else
        (void)parent;
#endif
        dup2(fd[1], STDOUT_FILENO);
        dup2(fd[1], STDERR_FILENO);
        close(fd[0]), close(fd[1]);
        char *argv[] = {(char *)blender, "-b", "--factory-startup", "--python", (char *)script, "--",
                        (char *)scene_path, (char *)out_path, NULL};
        execv(blender, argv);
        fprintf(stderr, "cannot run %s: %s\n", blender, strerror(errno));
        _exit(127);
    }
    close(fd[1]);
    FILE *f = fdopen(fd[0], "r");
    static tail t; /* quoted on failure; too large for the stack of a small tool */
    memset(&t, 0, sizeof t);
    bool done = false;
    char line[LINE_MAX_CHARS];
    while (f && fgets(line, sizeof line, f)) {
        size_t n = strlen(line);
        while (n && (line[n - 1] == '\n' || line[n - 1] == '\r')) line[--n] = '\0';
        int s;
        double c, sec;
        if (report(line, "progress", &s, &c, &sec)) {
            if (progress) progress(user, s, c, sec);
        } else if (report(line, "done", &s, &c, &sec)) {
            *samples = s, *change = c, *seconds = sec, done = true;
        } else if (n) {
            tail_add(&t, line);
        }
    }
    if (f) fclose(f);
    else close(fd[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && done;
    if (!ok) {
        char why[64];
        if (WIFEXITED(status)) snprintf(why, sizeof why, "exit status %d", WEXITSTATUS(status));
        else if (WIFSIGNALED(status)) snprintf(why, sizeof why, "killed by signal %d", WTERMSIG(status));
        else snprintf(why, sizeof why, "status %d", status);
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0) snprintf(why, sizeof why, "no result reported");
        phys_fail(err, NACRE_ERROR_IO, "Blender failed (%s: %s); its last lines:", blender, why);
        if (err) tail_quote(&t, err->message, sizeof err->message);
    }
    return ok;
}
