/* The cache of physical references: KEY.json (the scene rendered), KEY.f32 (the converged image,
 * raw float RGBA, row 0 on top) and KEY.txt (its size and how it converged, written last, so an
 * entry without it is not one). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "nacre/util.h"
#include "phys.h"

static bool mkdirs(char *path)
{
    for (char *p = path + 1; *p; ++p) {
        if (*p != '/') continue;
        *p = '\0';
        bool ok = mkdir(path, 0777) == 0 || errno == EEXIST;
        *p = '/';
        if (!ok) return false;
    }
    return mkdir(path, 0777) == 0 || errno == EEXIST;
}

bool phys_cache_dir(const char *dir, char *out, size_t len, nacre_error *err)
{
    const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    int n;
    if (dir) n = snprintf(out, len, "%s", dir);
    else if (xdg && *xdg) n = snprintf(out, len, "%s/nacre/phys", xdg);
    else if (home && *home) n = snprintf(out, len, "%s/.cache/nacre/phys", home);
    else return phys_fail(err, NACRE_ERROR_IO, "no cache directory: set XDG_CACHE_HOME or HOME, or give --cache DIR");
    if (n < 0 || (size_t)n >= len) return phys_fail(err, NACRE_ERROR_IO, "cache directory path too long");
    if (!mkdirs(out)) return phys_fail(err, NACRE_ERROR_IO, "cannot create the cache directory \"%s\": %s", out, strerror(errno));
    return true;
}

static void entry(char *buf, size_t len, const char *dir, const char *key, const char *ext)
{
    snprintf(buf, len, "%s/%s.%s", dir, key, ext);
}

bool phys_cache_load(const char *dir, const char *key, int width, int height, phys_result *r)
{
    char path[4200];
    entry(path, sizeof path, dir, key, "txt");
    FILE *f = fopen(path, "r");
    if (!f) return false;
    int w = 0, h = 0, samples = 0;
    double change = 0, seconds = 0;
    bool ok = fscanf(f, "nacre-phys 1 %d %d %d %lf %lf", &w, &h, &samples, &change, &seconds) == 5 && w == width &&
              h == height;
    fclose(f);
    if (!ok) return false;
    size_t count = (size_t)w * (size_t)h * 4;
    float *px = malloc(count * sizeof *px);
    entry(path, sizeof path, dir, key, "f32");
    f = px ? fopen(path, "rb") : NULL;
    ok = f && fread(px, sizeof *px, count, f) == count && fgetc(f) == EOF;
    if (f) fclose(f);
    if (!ok) {
        free(px);
        return false;
    }
    *r = (phys_result){.image = {w, h, px}, .samples = samples, .change = change, .seconds = seconds};
    return true;
}

bool phys_cache_store(const char *dir, const char *key, const char *raw, int width, int height, int samples,
                      double change, double seconds, phys_result *r, nacre_error *err)
{
    char path[4200], msg[512];
    struct stat st;
    if (stat(raw, &st) != 0 || (size_t)st.st_size != (size_t)width * (size_t)height * 4 * sizeof(float)) {
        remove(raw);
        return phys_fail(err, NACRE_ERROR_IO, "the image Blender wrote for %s is not %dx%d RGBA float", key, width,
                         height);
    }
    entry(path, sizeof path, dir, key, "f32");
    if (!nacre_temp_commit(raw, path, msg, sizeof msg)) return phys_fail(err, NACRE_ERROR_IO, "cache: %s", msg);
    entry(path, sizeof path, dir, key, "txt");
    nacre_atomic_file a;
    if (!nacre_atomic_open(&a, path, msg, sizeof msg)) return phys_fail(err, NACRE_ERROR_IO, "cache: %s", msg);
    fprintf(a.f, "nacre-phys 1 %d %d %d %.9g %.9g\n", width, height, samples, change, seconds);
    if (!nacre_atomic_commit(&a, msg, sizeof msg)) return phys_fail(err, NACRE_ERROR_IO, "cache: %s", msg);
    if (!phys_cache_load(dir, key, width, height, r)) return phys_fail(err, NACRE_ERROR_IO, "cache: cannot read %s back", key);
    return true;
}
