#include "testlib.h"

#include <stdlib.h>
#include <sys/stat.h>

int nt_passed, nt_failed;

int nt_finish(const char *suite)
{
    printf("%s: %d passed, %d failed\n", suite, nt_passed, nt_failed);
    return nt_failed ? 1 : 0;
}

const char *nt_src(const char *rel)
{
    static char buf[4096];
    const char *root = getenv("NACRE_SOURCE_DIR");
    snprintf(buf, sizeof buf, "%s/%s", root ? root : ".", rel);
    return buf;
}

const char *nt_write_temp(const char *name, const char *text)
{
    static char buf[4096];
    if (strlen(name) > 512) return NULL;
    const char *bin = getenv("NACRE_BINARY_DIR");
    char dir[3072];
    snprintf(dir, sizeof dir, "%s/test-scratch", bin ? bin : "/tmp");
    mkdir(dir, 0755);
    snprintf(buf, sizeof buf, "%s/%s", dir, name);
    FILE *f = fopen(buf, "wb");
    if (!f) return NULL;
    fputs(text, f);
    fclose(f);
    return buf;
}
