#include "fuzz_tempfile.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Harness state, not library state: one directory per fuzzing process, removed at exit. */
static char dir[256];
static char path[320];

static void cleanup(void)
{
    if (path[0]) unlink(path);
    if (dir[0]) rmdir(dir);
}

const char *fuzz_write_temp(const uint8_t *data, size_t size, const char *ext)
{
    if (!dir[0]) {
        const char *tmp = getenv("TMPDIR");
        snprintf(dir, sizeof dir, "%s/nacre-fuzz-XXXXXX", tmp && *tmp ? tmp : "/tmp");
        if (!mkdtemp(dir)) {
            dir[0] = '\0';
            return NULL;
        }
        atexit(cleanup);
    }
    if (path[0]) unlink(path);
    snprintf(path, sizeof path, "%s/input%s", dir, ext);
    FILE *f = fopen(path, "wb");
    if (!f) return NULL;
    size_t n = size ? fwrite(data, 1, size, f) : 0;
    fclose(f);
    return n == size ? path : NULL;
}
