/* Orbit camera and light, in the engine's conventions (nacre_camera): yaw about +Y from +Z,
 * pitch up, degrees. Left drag orbits, Shift+left drag moves the light, right or middle drag (or
 * Ctrl+left) pans, the wheel zooms. */
#include <math.h>
#include <string.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "camera.h"

static const float DEG = 3.14159265358979f / 180.0f;
static const float ORBIT_DEG_PER_PIXEL = 0.35f;

static float clampf(float v, float lo, float hi) { return v < lo ? lo : v > hi ? hi : v; }
/* Angles in (-180, 180], as the panel's sliders show them. */
static float wrap_deg(float a)
{
    a = fmodf(a, 360.0f);
    return a > 180.0f ? a - 360.0f : a <= -180.0f ? a + 360.0f : a;
}

void view_camera_init(view_camera *c, const float view[3], int view_n, const float light[2])
{
    memset(c, 0, sizeof *c);
    c->home[0] = view[0], c->home[1] = view[1], c->home[2] = view_n == 3 ? view[2] : 0;
    c->home[3] = light[0], c->home[4] = light[1];
    view_camera_reset(c);
}

void view_camera_fit(view_camera *c, const nacre_mesh *mesh)
{
    view_camera_fit_bounds(c, mesh->bounds_min, mesh->bounds_max);
}

void view_camera_fit_bounds(view_camera *c, const float bmin[3], const float bmax[3])
{
    float r2 = 0;
    for (int i = 0; i < 3; ++i) {
        float h = 0.5f * (bmax[i] - bmin[i]);
        r2 += h * h;
    }
    c->radius = sqrtf(r2) > 1e-6f ? sqrtf(r2) : 1e-6f;
    c->fit_distance = 2.6f * c->radius; /* the engine's fit (camera.c) */
    memset(c->target, 0, sizeof c->target);
    c->distance = c->home[2];
}

void view_camera_reset(view_camera *c)
{
    c->yaw = c->home[0], c->pitch = c->home[1], c->distance = c->home[2];
    c->light_yaw = c->home[3], c->light_pitch = c->home[4];
    memset(c->target, 0, sizeof c->target);
}

/* The camera's right and up vectors, as the engine's look-at builds them. */
static void basis(const view_camera *c, float s[3], float u[3])
{
    float d[3];
    nacre_light_direction(c->yaw, c->pitch, d);
    float f[3] = {-d[0], -d[1], -d[2]}, up[3] = {0, 1, 0};
    if (fabsf(f[1]) > 0.999f) up[1] = 0, up[2] = f[1] > 0 ? 1.0f : -1.0f;
    s[0] = f[1] * up[2] - f[2] * up[1], s[1] = f[2] * up[0] - f[0] * up[2], s[2] = f[0] * up[1] - f[1] * up[0];
    float l = sqrtf(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int i = 0; i < 3; ++i) s[i] /= l;
    u[0] = s[1] * f[2] - s[2] * f[1], u[1] = s[2] * f[0] - s[0] * f[2], u[2] = s[0] * f[1] - s[1] * f[0];
}

bool view_camera_input(view_camera *c, view_input *in, int fb_height)
{
    bool changed = false;
    float dx = (float)in->drag_dx[0], dy = (float)in->drag_dy[0];
    int mods = in->press_mods[0];
    float pan_dx = (float)(in->drag_dx[1] + in->drag_dx[2]), pan_dy = (float)(in->drag_dy[1] + in->drag_dy[2]);
    if (dx != 0 || dy != 0) {
        if (mods & GLFW_MOD_SHIFT) {
            c->light_yaw = wrap_deg(c->light_yaw - dx * ORBIT_DEG_PER_PIXEL);
            c->light_pitch = clampf(c->light_pitch + dy * ORBIT_DEG_PER_PIXEL, -89.0f, 89.0f);
        } else if (mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT)) {
            pan_dx += dx, pan_dy += dy;
        } else {
            c->yaw = wrap_deg(c->yaw - dx * ORBIT_DEG_PER_PIXEL);
            c->pitch = clampf(c->pitch + dy * ORBIT_DEG_PER_PIXEL, -89.0f, 89.0f);
        }
        changed = true;
    }
    float dist = c->distance > 0 ? c->distance : c->fit_distance * (c->fit_scale > 1.0f ? c->fit_scale : 1.0f);
    if (pan_dx != 0 || pan_dy != 0) {
        /* One pixel moves the orbit centre by one pixel's worth at its depth (35 degree fov). */
        float per_px = 2.0f * dist * tanf(17.5f * DEG) / (float)(fb_height > 0 ? fb_height : 1);
        float s[3], u[3];
        basis(c, s, u);
        for (int i = 0; i < 3; ++i) c->target[i] += (-pan_dx * s[i] + pan_dy * u[i]) * per_px;
        /* The engine's depth range covers twice the radius about the orbit centre. */
        float len = sqrtf(c->target[0] * c->target[0] + c->target[1] * c->target[1] + c->target[2] * c->target[2]);
        if (len > c->radius)
            for (int i = 0; i < 3; ++i) c->target[i] *= c->radius / len;
        changed = true;
    }
    if (in->scroll != 0) {
        c->distance = clampf(dist * powf(0.88f, (float)in->scroll), 1.05f * c->radius, 20.0f * c->fit_distance);
        changed = true;
    }
    return changed;
}

void view_camera_frame(const view_camera *c, nacre_frame_desc *out)
{
    memset(out, 0, sizeof *out);
    out->camera.yaw_deg = c->yaw;
    out->camera.pitch_deg = c->pitch;
    float scale = c->fit_scale > 1.0f ? c->fit_scale : 1.0f;
    out->camera.distance = c->distance > 0                          ? c->distance
                           : c->fit_given || c->fit_scale > 1.0f ? c->fit_distance * scale
                                                                 : 0; /* the engine's fit */
    out->camera.shift[0] = c->shift_x;
    memcpy(out->camera.target, c->target, sizeof c->target);
    /* As nacre render: one white directional light. */
    out->light_count = 1;
    out->lights[0] = (nacre_light){.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1};
    nacre_light_direction(c->light_yaw, c->light_pitch, out->lights[0].direction);
}
