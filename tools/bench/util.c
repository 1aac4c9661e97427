/* Small helpers the bench files share: medians, a clock, filling a nacre_error, messages, hashing. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "bench.h"
#include "nacre/util.h"

double bench_median(double *v, int n)
{
    if (n <= 0) return NAN;
    for (int i = 1; i < n; ++i) /* insertion sort: n is small */
        for (int j = i; j > 0 && v[j - 1] > v[j]; --j) {
            double t = v[j];
            v[j] = v[j - 1], v[j - 1] = t;
        }
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double bench_now_s(void) { return nacre_now_ms() * 1e-3; }

nacre_result bench_fail(nacre_error *err, nacre_result code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        err->src_file = NULL, err->src_line = 0;
        va_end(ap);
    }
    return code;
}

void bench_say(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("nacre: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

uint64_t bench_fnv(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

uint64_t bench_hash_file(uint64_t h, const char *path)
{
    FILE *f = path ? fopen(path, "rb") : NULL;
    if (!f) return bench_fnv(h, "nofile", 6);
    unsigned char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) h = bench_fnv(h, buf, n);
    fclose(f);
    return h;
}

nacre_frame_desc bench_view_frame(const bench_view *v)
{
    nacre_frame_desc fd = {.camera = {.yaw_deg = v->yaw, .pitch_deg = v->pitch},
                           .light_count = 1,
                           .lights[0] = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1}};
    nacre_light_direction(v->light_yaw, v->light_pitch, fd.lights[0].direction);
    fd.lights[0].shadows = v->shadows;
    return fd;
}
