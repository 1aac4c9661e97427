#include "test_stability_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_util.h"
#include "testlib.h"

static const double DEG = 3.14159265358979323846 / 180.0;

bool st_render(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, const st_opts *o,
               const char *label, st_frame *out)
{
    memset(out, 0, sizeof *out);
    st_opts def = {0};
    if (!o) o = &def;
    nacre_frame_desc f0 = {.light_count = 1};
    f0.lights[0] = st_light_along((const float[3]){0, 0, 1}, 1.0f);
    const nacre_frame_desc *frame = o->frame ? o->frame : &f0;
    nacre_renderer_desc d = {.material = m, .mesh = mesh, .width = o->width ? o->width : 64,
                             .height = o->height ? o->height : 64, .path = o->path,
                             .lightmap_precision = o->precision};
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_result res = nacre_renderer_create(ctx, &d, &r, &err);
    if (res == NACRE_OK) res = nacre_renderer_render(r, frame, &err);
    if (res == NACRE_OK) res = nacre_renderer_read_image(r, &out->img, &err);
    if (res != NACRE_OK) {
        CHECK_MSG(0, "%s: %s: %s", label, nacre_result_name(res), err.message);
        nacre_renderer_destroy(r);
        return false;
    }
    out->nonfinite = rt_count_nonfinite(&out->img);
    rt_image_info info = rt_inspect(&out->img);
    out->covered = info.covered;
    out->max_rgb = info.covered ? info.max_rgb : 0;
    if (m->lighting == NACRE_LIGHTING_LIGHTMAP) {
        for (int k = 0; k < m->layer_count; ++k) {
            nacre_image lm;
            if (nacre_renderer_read_lightmap(r, k, &lm, &err) != NACRE_OK) {
                CHECK_MSG(0, "%s: light map %d: %s", label, k, err.message);
                continue;
            }
            out->lm_nonfinite += rt_count_nonfinite(&lm);
            size_t n = (size_t)lm.width * lm.height;
            for (size_t i = 0; i < n; ++i)
                for (int c = 0; c < 3; ++c)
                    if (isfinite(lm.rgba[4 * i + c]) && lm.rgba[4 * i + c] > out->lm_max) out->lm_max = lm.rgba[4 * i + c];
            out->lm_layers++;
            if (o->keep_lightmaps && o->lm) o->lm[k] = lm;
            else nacre_image_free(&lm);
        }
    }
    nacre_renderer_destroy(r);
    CHECK_MSG(out->nonfinite == 0, "%s: %zu non-finite image channels", label, out->nonfinite);
    CHECK_MSG(out->lm_nonfinite == 0, "%s: %zu non-finite light-map channels", label, out->lm_nonfinite);
    return true;
}

void st_frame_free(st_frame *f) { nacre_image_free(&f->img); }

st_diff st_image_diff(const nacre_image *a, const nacre_image *b)
{
    st_diff d = {0};
    if (a->width != b->width || a->height != b->height) {
        d.max_abs = d.rmse = INFINITY;
        return d;
    }
    double sum = 0;
    size_t n = (size_t)a->width * a->height;
    for (size_t i = 0; i < n; ++i) {
        const float *p = a->rgba + 4 * i, *q = b->rgba + 4 * i;
        if (!(p[3] > 0.5f && q[3] > 0.5f)) continue;
        d.pixels++;
        for (int c = 0; c < 3; ++c) {
            double e = fabs((double)p[c] - q[c]);
            if (!(e <= d.max_abs)) d.max_abs = e; /* NaN wins */
            sum += e * e;
        }
    }
    d.rmse = d.pixels ? sqrt(sum / (3.0 * d.pixels)) : 0;
    return d;
}

bool st_bisect(st_render_fn fn, void *user, double a, double b, int levels, double *diffs)
{
    st_frame fa, fb, fm;
    if (!fn(a, user, &fa)) return false;
    if (!fn(b, user, &fb)) {
        st_frame_free(&fa);
        return false;
    }
    diffs[0] = st_image_diff(&fa.img, &fb.img).max_abs;
    bool ok = true;
    for (int l = 1; l <= levels && ok; ++l) {
        double m = 0.5 * (a + b);
        if (!(ok = fn(m, user, &fm))) break;
        double da = st_image_diff(&fa.img, &fm.img).max_abs, db = st_image_diff(&fm.img, &fb.img).max_abs;
        if (da >= db) {
            st_frame_free(&fb);
            fb = fm, b = m, diffs[l] = da;
        } else {
            st_frame_free(&fa);
            fa = fm, a = m, diffs[l] = db;
        }
    }
    st_frame_free(&fa);
    st_frame_free(&fb);
    return ok;
}

double st_energy_excess(const nacre_image *img, const float limit[3])
{
    double worst = -INFINITY;
    size_t n = (size_t)img->width * img->height;
    for (size_t i = 0; i < n; ++i) {
        const float *p = img->rgba + 4 * i;
        if (!(p[3] > 0.5f)) continue;
        for (int c = 0; c < 3; ++c) {
            double e = (double)p[c] - limit[c];
            if (!(e <= worst)) worst = e;
        }
    }
    return worst;
}

void st_tilted_normal(double tilt_deg, float out[3])
{
    double t = tilt_deg * DEG;
    out[0] = 0;
    out[1] = (float)-sin(t);
    out[2] = (float)cos(t);
}

nacre_mesh *st_tilted_plane(double tilt_deg)
{
    nacre_mesh *m = NULL;
    if (nacre_mesh_create_builtin("plane", &m, NULL) != NACRE_OK) return NULL;
    float n[3];
    st_tilted_normal(tilt_deg, n);
    for (uint32_t i = 0; i < m->vertex_count; ++i) {
        memcpy(m->vertices[i].normal, n, sizeof n);
        m->vertices[i].tangent[0] = 1, m->vertices[i].tangent[1] = 0, m->vertices[i].tangent[2] = 0;
    }
    return m;
}

nacre_light st_light_along(const float d[3], float intensity)
{
    nacre_light l = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = intensity};
    memcpy(l.direction, d, sizeof l.direction);
    return l;
}

static char *dup_or_null(const char *s) { return s ? rt_strdup(s) : NULL; }

nacre_material *st_material_copy(const nacre_material *m)
{
    nacre_material *c = malloc(sizeof *c);
    if (!c) return NULL;
    *c = *m;
    c->path = dup_or_null(m->path);
    c->name = dup_or_null(m->name);
    c->units = dup_or_null(m->units);
#define DUP_SURFACE(f) c->f = dup_or_null(m->f);
    NACRE_SURFACE_MAPS(DUP_SURFACE)
#undef DUP_SURFACE
    for (int k = 0; k < NACRE_MAX_LAYERS; ++k) {
        nacre_layer *l = &c->layers[k];
        l->name = dup_or_null(l->name);
        l->base_path = dup_or_null(l->base_path);
        l->opacity_path = dup_or_null(l->opacity_path);
        l->normal_path = dup_or_null(l->normal_path);
    }
    return c;
}

static const double ST_TAU = 6.283185307179586;

void st_base_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    p[0] = (float)(0.5 + 0.5 * sin(ST_TAU * 3 * u));
    p[1] = (float)(0.5 + 0.5 * cos(ST_TAU * 2 * v));
    p[2] = (float)(0.5 + 0.5 * sin(ST_TAU * (u + v) * 2));
    double a = 0.5 + 0.6 * sin(ST_TAU * u) * sin(ST_TAU * v);
    p[3] = (float)(a < 0 ? 0 : a > 1 ? 1 : a);
}

void st_bump_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    double x = 0.8 * sin(ST_TAU * 2 * u), y = 0.8 * cos(ST_TAU * 2 * v), z = 1.0, l = sqrt(x * x + y * y + z * z);
    p[0] = (float)(0.5 + 0.5 * x / l), p[1] = (float)(0.5 + 0.5 * y / l), p[2] = (float)(0.5 + 0.5 * z / l);
    p[3] = 1;
}
