/* scene_pick.c - nacre_scene_pick: the object under a pixel, by a CPU ray cast. The ray comes
 * from nacre_camera_eval's view-projection inverted (so it matches what the renderer draws) and
 * is tested against every triangle of every object (Moller-Trumbore); the nearest hit wins. A
 * pick is one ray per click, so no acceleration structure is kept. */
#include <math.h>
#include <stdbool.h>

#include "nacre/util.h"
#include "nacre/scene.h"
#include "scene_internal.h"

bool scene_unproject(const double inv[16], double x, double y, double z, double out[3])
{
    double p[4];
    for (int r = 0; r < 4; r++) p[r] = inv[r] * x + inv[4 + r] * y + inv[8 + r] * z + inv[12 + r];
    if (!(fabs(p[3]) > 0)) return false;
    for (int r = 0; r < 3; r++) out[r] = p[r] / p[3];
    return true;
}

/* Distance along the ray (o, d) to triangle (a, b, c), or INFINITY; both faces count. */
static double hit(const double o[3], const double d[3], const float *a, const float *b, const float *c)
{
    double e1[3], e2[3], p[3], t[3], q[3];
    for (int k = 0; k < 3; k++) e1[k] = (double)b[k] - a[k], e2[k] = (double)c[k] - a[k], t[k] = o[k] - a[k];
    p[0] = d[1] * e2[2] - d[2] * e2[1], p[1] = d[2] * e2[0] - d[0] * e2[2], p[2] = d[0] * e2[1] - d[1] * e2[0];
    double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (!(fabs(det) > 1e-30)) return INFINITY;
    double u = (t[0] * p[0] + t[1] * p[1] + t[2] * p[2]) / det;
    if (u < 0 || u > 1) return INFINITY;
    q[0] = t[1] * e1[2] - t[2] * e1[1], q[1] = t[2] * e1[0] - t[0] * e1[2], q[2] = t[0] * e1[1] - t[1] * e1[0];
    double v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
    if (v < 0 || u + v > 1) return INFINITY;
    double dist = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
    return dist > 0 ? dist : INFINITY;
}

int nacre_scene_pick(const nacre_scene *s, const nacre_camera *cam, int width, int height, float x, float y)
{
    if (!s || !cam || width <= 0 || height <= 0) return -1;
    float vp[16], eye[3];
    nacre_camera_eval(cam, s->bounds_min, s->bounds_max, width, height, vp, eye);
    double a[16], inv[16];
    for (int i = 0; i < 16; i++) a[i] = vp[i];
    if (!nacre_mat4_invert(a, inv)) return -1;
    /* Vulkan clip space: x right and y down in [-1, 1], depth 0 (near) to 1 (far). */
    double nx = 2.0 * x / width - 1.0, ny = 2.0 * y / height - 1.0, p0[3], p1[3], dir[3];
    if (!scene_unproject(inv, nx, ny, 0.0, p0) || !scene_unproject(inv, nx, ny, 1.0, p1)) return -1;
    for (int k = 0; k < 3; k++) dir[k] = p1[k] - p0[k];
    int best = -1;
    double best_t = INFINITY;
    for (uint32_t i = 0; i < s->object_count; i++) {
        const nacre_mesh *m = s->objects[i].mesh;
        for (uint32_t f = 0; f + 2 < m->index_count; f += 3) {
            double t = hit(p0, dir, m->vertices[m->indices[f]].position, m->vertices[m->indices[f + 1]].position,
                           m->vertices[m->indices[f + 2]].position);
            if (t < best_t) best_t = t, best = (int)i;
        }
    }
    return best;
}
