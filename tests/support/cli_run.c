/* cli_run.h: the nacre CLI from a test. */
#include "cli_run.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testlib.h"

static char dir[1024], nacre[1024];

void cr_init(const char *name)
{
    const char *bin = getenv("NACRE_BINARY_DIR");
    snprintf(nacre, sizeof nacre, "%s/nacre", bin ? bin : "build");
    char parent[1024];
    snprintf(parent, sizeof parent, "%s/test-scratch", bin ? bin : "/tmp");
    mkdir(parent, 0755);
    snprintf(dir, sizeof dir, "%.900s/%.60s-%d", parent, name, (int)getpid());
    mkdir(dir, 0755);
}

int cr_finish(const char *name, int rc)
{
    if (rc == 0) {
        char cmd[2100];
        snprintf(cmd, sizeof cmd, "PATH=/usr/bin:/bin rm -rf '%s'", dir);
        if (system(cmd) != 0) fprintf(stderr, "%s: could not remove %s\n", name, dir);
    }
    return rc;
}

bool cr_on_path(const char *program)
{
    const char *path = getenv("PATH");
    char buf[4096];
    for (const char *p = path ? path : ""; *p;) {
        const char *c = strchr(p, ':');
        size_t n = c ? (size_t)(c - p) : strlen(p);
        snprintf(buf, sizeof buf, "%.*s/%s", (int)n, p, program);
        if (n && access(buf, X_OK) == 0) return true;
        p += n + (c ? 1 : 0);
    }
    return false;
}

int cr_run(const char *env, const char *args)
{
    char cmd[16384];
    snprintf(cmd, sizeof cmd, "%s '%s' %s >'%s/out' 2>'%s/err'", env, nacre, args, dir, dir);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

char *cr_slurp(const char *name)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    static char buf[65536];
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    if (f) fclose(f);
    buf[n] = '\0';
    return buf;
}

const char *cr_in_dir(const char *name)
{
    static char p[4][4096];
    static int k;
    k = (k + 1) % 4;
    snprintf(p[k], sizeof p[k], "%s/%s", dir, name);
    return p[k];
}

void cr_write_file(const char *name, const char *text)
{
    FILE *f = fopen(cr_in_dir(name), "w");
    if (f) fputs(text, f), fclose(f);
}

bool cr_read_image(const char *name, nacre_image *img)
{
    nacre_error err = {0};
    bool ok = nacre_image_read(cr_in_dir(name), img, &err) == NACRE_OK;
    CHECK_MSG(ok, "%s", err.message);
    return ok;
}
