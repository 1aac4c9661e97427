#include "render_util.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "nacre/util.h"
#include "testlib.h"

/* Validation messages are printed as they arrive so a failing test shows what went wrong. */
static void on_log(void *user, nacre_log_level level, const char *message)
{
    (void)user;
    if (level == NACRE_LOG_VALIDATION_ERROR) fprintf(stderr, "VALIDATION: %s\n", message);
}

nacre_context *rt_context_create(void)
{
    nacre_context *ctx = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_context_create(&(nacre_context_desc){.log = on_log}, &ctx, &err);
    if (r == NACRE_ERROR_NO_DEVICE) {
        printf("SKIP: no Vulkan device: %s\n", err.message);
        exit(77);
    }
    if (r != NACRE_OK) {
        fprintf(stderr, "nacre_context_create: %s: %s\n", nacre_result_name(r), err.message);
        exit(1);
    }
    printf("device: %s (%s), validation %s\n", nacre_context_device_name(ctx), nacre_context_device_type(ctx),
           nacre_context_validation_enabled(ctx) ? "on" : "off");
    return ctx;
}

void rt_context_finish(nacre_context *ctx)
{
    uint32_t n = nacre_context_validation_errors(ctx);
    CHECK_MSG(n == 0, "%u validation errors", n);
    nacre_context_destroy(ctx);
}

const char *rt_scratch(char *buf, size_t len, const char *name)
{
    const char *bin = getenv("NACRE_BINARY_DIR");
    char dir[2048];
    snprintf(dir, sizeof dir, "%s/test-scratch", bin ? bin : "/tmp");
    mkdir(dir, 0755);
    snprintf(buf, len, "%s/%s", dir, name);
    return buf;
}

char *rt_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

int rt_list_materials(char **out, int max)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", nt_src("materials"));
    DIR *d = opendir(dir);
    if (!d) return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) && n < max) {
        size_t len = strlen(e->d_name);
        if (len > 5 && strcmp(e->d_name + len - 5, ".json") == 0) {
            char path[4096 + 256];
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            out[n++] = rt_strdup(path);
        }
    }
    closedir(d);
    qsort(out, (size_t)n, sizeof *out, cmp_str);
    return n;
}

const char *rt_stem(char *buf, size_t len, const char *path)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    const char *dot = strrchr(base, '.');
    int n = dot ? (int)(dot - base) : (int)strlen(base);
    snprintf(buf, len, "%.*s", n, base);
    return buf;
}

nacre_light rt_dir_light(float yaw_deg, float pitch_deg, float intensity, float r, float g, float b)
{
    nacre_light l = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {r, g, b}, .intensity = intensity};
    nacre_light_direction(yaw_deg, pitch_deg, l.direction);
    return l;
}

bool rt_render(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, int w, int h,
               nacre_shading_path path, const nacre_frame_desc *frame, nacre_image *out,
               nacre_renderer **keep)
{
    nacre_error err = {0};
    nacre_renderer *r = NULL;
    memset(out, 0, sizeof *out);
    if (keep) *keep = NULL;
    nacre_result res = nacre_renderer_create(
        ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = w, .height = h, .path = path}, &r, &err);
    if (res == NACRE_OK) res = nacre_renderer_render(r, frame, &err);
    if (res == NACRE_OK) res = nacre_renderer_read_image(r, out, &err);
    if (res != NACRE_OK) {
        fprintf(stderr, "render of %s on %s failed: %s: %s\n", m->name ? m->name : "?", mesh->name ? mesh->name : "?",
                nacre_result_name(res), err.message);
        nacre_renderer_destroy(r);
        return false;
    }
    if (keep) *keep = r;
    else nacre_renderer_destroy(r);
    return true;
}

size_t rt_count_nonfinite(const nacre_image *img)
{
    size_t n = 0, total = (size_t)img->width * (size_t)img->height * 4;
    for (size_t i = 0; i < total; ++i)
        if (!isfinite(img->rgba[i])) n++;
    return n;
}

rt_image_info rt_inspect(const nacre_image *img)
{
    rt_image_info info = {.min_rgb = INFINITY, .max_rgb = -INFINITY};
    info.pixels = (size_t)img->width * (size_t)img->height;
    info.nonfinite = rt_count_nonfinite(img);
    for (size_t i = 0; i < info.pixels; ++i) {
        const float *p = img->rgba + 4 * i;
        if (!(p[3] > 0.5f)) continue;
        info.covered++;
        for (int c = 0; c < 3; ++c) {
            if (!isfinite(p[c])) continue;
            if (p[c] < info.min_rgb) info.min_rgb = p[c];
            if (p[c] > info.max_rgb) info.max_rgb = p[c];
        }
    }
    return info;
}

bool rt_write_texture(const char *path, int w, int h, bool encoded, rt_texel_fn fn, const void *user)
{
    nacre_image img = {w, h, malloc(sizeof(float) * 4 * (size_t)w * (size_t)h)};
    if (!img.rgba) return false;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float *p = img.rgba + 4 * ((size_t)y * w + x);
            fn((x + 0.5) / w, (y + 0.5) / h, user, p);
            /* The writer sRGB-encodes colour; hand it the decoded value of the wanted bytes. */
            if (encoded)
                for (int c = 0; c < 3; ++c) p[c] = (float)nacre_srgb_decode(p[c]);
        }
    nacre_error err = {0};
    nacre_result r = nacre_image_write(path, &img, &err);
    free(img.rgba);
    if (r != NACRE_OK) fprintf(stderr, "cannot write %s: %s\n", path, err.message);
    return r == NACRE_OK;
}

const char *rt_mode_name(nacre_lighting l) { return nacre_lighting_name(l); }

bool rt_copy_file(const char *from, const char *to)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    bool ok = a && b;
    char buf[65536];
    size_t n;
    while (ok && (n = fread(buf, 1, sizeof buf, a)) > 0) ok = fwrite(buf, 1, n, b) == n;
    if (a) fclose(a);
    if (b && fclose(b) != 0) ok = false;
    return ok;
}

double rt_max_diff(const nacre_image *a, const nacre_image *b)
{
    if (!a->rgba || !b->rgba || a->width != b->width || a->height != b->height) return INFINITY;
    double d = 0;
    for (size_t i = 0; i < (size_t)a->width * a->height * 4; ++i) d = fmax(d, fabs(a->rgba[i] - b->rgba[i]));
    return d;
}

bool rt_load(const char *material_rel, const char *builtin_mesh, nacre_material **m, nacre_mesh **mesh)
{
    nacre_error err = {0};
    *m = NULL, *mesh = NULL;
    bool ok = nacre_material_load(nt_src(material_rel), m, &err) == NACRE_OK &&
              nacre_mesh_create_builtin(builtin_mesh, mesh, &err) == NACRE_OK;
    CHECK_MSG(ok, "%s", err.message);
    return ok;
}

nacre_image rt_make_env(int w, int h, float base, float spot, double yaw, double pitch, double deg)
{
    const double pi = 3.14159265358979323846;
    nacre_image img = {w, h, calloc((size_t)w * (size_t)h * 4, sizeof(float))};
    double s[3];
    nacre_env_direction(0.5 - yaw / 360.0, 0.5 - pitch / 180.0, 0, s);
    for (int j = 0; j < h && img.rgba; ++j)
        for (int i = 0; i < w; ++i) {
            double d[3];
            nacre_env_direction((i + 0.5) / w, (j + 0.5) / h, 0, d);
            float v = d[0] * s[0] + d[1] * s[1] + d[2] * s[2] > cos(deg * pi / 180) ? spot : base;
            float *p = img.rgba + ((size_t)j * (size_t)w + (size_t)i) * 4;
            p[0] = p[1] = p[2] = v, p[3] = 1;
        }
    return img;
}

/* PSNR of `got` against `want` over the pixels both cover, peak = the brightest channel of want. */
double rt_psnr(const nacre_image *got, const nacre_image *want, size_t *covered)
{
    double se = 0, peak = 0;
    size_t n = 0;
    for (size_t i = 0; i < (size_t)want->width * want->height; ++i) {
        const float *a = got->rgba + 4 * i, *b = want->rgba + 4 * i;
        if (!(a[3] > 0.5f) || !(b[3] > 0.5f)) continue;
        for (int c = 0; c < 3; ++c) {
            double d = (double)a[c] - b[c];
            se += isfinite(d) ? d * d : 1e6;
            if (b[c] > peak) peak = b[c];
        }
        n++;
    }
    *covered = n;
    if (n == 0 || !(peak > 0)) return 0;
    double mse = se / (3.0 * (double)n);
    return mse > 0 ? 10.0 * log10(peak * peak / mse) : 200.0;
}
