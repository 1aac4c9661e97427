/* Progress lines (cli_progress.h): the main thread names its stages, a watcher thread repeats
 * the one in hand every two seconds. Plain lines, no carriage returns: a terminal and a log read
 * the same. */
#define _POSIX_C_SOURCE 200809L

#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "cli_progress.h"
#include "nacre/util.h"

#define REPEAT_S 2.0

static struct {
    pthread_mutex_t lock;
    pthread_cond_t wake;
    pthread_t thread;
    bool on, running, stop, printed;
    const char *cmd;
    double start_ms, after_s, last_s; /* last_s: when the stage was last printed, -1 not yet */
    char stage[256];
} g = {.lock = PTHREAD_MUTEX_INITIALIZER, .wake = PTHREAD_COND_INITIALIZER};

static double elapsed_s(void) { return (nacre_now_ms() - g.start_ms) / 1000.0; }

/* With the lock held. */
static void print_stage(double t)
{
    fprintf(stderr, "nacre: %s: %s (%.1f s)\n", g.cmd, g.stage, t);
    fflush(stderr);
    g.printed = true;
    g.last_s = t;
}

static void *watch(void *arg)
{
    (void)arg;
    pthread_mutex_lock(&g.lock);
    while (!g.stop) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 100 * 1000 * 1000;
        if (ts.tv_nsec >= 1000000000L) ts.tv_sec++, ts.tv_nsec -= 1000000000L;
        pthread_cond_timedwait(&g.wake, &g.lock, &ts);
        double t = elapsed_s();
        if (!g.stop && g.stage[0] && t >= g.after_s && (g.last_s < 0 || t - g.last_s >= REPEAT_S)) print_stage(t);
    }
    pthread_mutex_unlock(&g.lock);
    return NULL;
}

void cli_progress_start(const char *cmd, bool force)
{
    g.on = force || isatty(STDERR_FILENO);
    if (!g.on) return;
    const char *after = getenv("NACRE_PROGRESS_AFTER_S");
    char *end = NULL;
    double a = after ? strtod(after, &end) : 2.0;
    g.after_s = after && end != after && a >= 0 ? a : 2.0;
    g.cmd = cmd;
    g.start_ms = nacre_now_ms();
    g.last_s = -1;
    g.stage[0] = '\0';
    g.stop = g.printed = false;
    /* Without the thread the stages are still printed as they begin. */
    g.running = pthread_create(&g.thread, NULL, watch, NULL) == 0;
}

void cli_progress_stage(const char *fmt, ...)
{
    if (!g.on) return;
    pthread_mutex_lock(&g.lock);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(g.stage, sizeof g.stage, fmt, ap);
    va_end(ap);
    g.last_s = -1;
    double t = elapsed_s();
    if (t >= g.after_s) print_stage(t);
    pthread_mutex_unlock(&g.lock);
}

void cli_progress_stop(void)
{
    if (!g.on) return;
    pthread_mutex_lock(&g.lock);
    g.stop = true;
    pthread_cond_signal(&g.wake);
    pthread_mutex_unlock(&g.lock);
    if (g.running) pthread_join(g.thread, NULL);
    g.running = false;
    if (g.printed) fprintf(stderr, "nacre: %s: done (%.1f s)\n", g.cmd, elapsed_s());
    g.on = false;
}
