/* nacre/anim.h: a glTF file's clips posed onto the mesh nacre_mesh_load made of it.
 *
 * The mesh is the file's merged triangles, finished (light-map UVs, maybe vertices split at UV
 * seams, skirts after the triangles), and its triangles are the file's in the same order. So
 * every mesh vertex below the skirts is the file vertex its triangle corners name (the map,
 * checked against the rest positions when loading), and every skirt vertex is the fixed
 * barycentric blend of the border triangle it extends (found again from its light-map UV) or a
 * copy of its own edge vertex, as uv_skirt.c made it. A frame is: the channels sampled onto the
 * rest pose (anim_sample.c), the file's triangles rebuilt in that pose (nacre_io_gltf_rig_pose),
 * and the positions, normals and tangents copied through the map. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "anim_internal.h"
#include "anim_sample.h"
#include "error.h"
#include "io.h"
#include "mesh_build.h"
#include "nacre/anim.h"

nacre_anim *nacre_anim_retain(nacre_anim *a)
{
    if (a) a->refs++;
    return a;
}

void nacre_anim_destroy(nacre_anim *a)
{
    if (!a || --a->refs > 0) return;
    nacre_io_gltf_rig_free(&a->rig);
    nacre_io_gltf_rig_gpu_free(&a->gpu);
    free(a->pose), free(a->weights), free(a->src), free(a->skirt), free(a->rest_tangent);
    free(a);
}

uint32_t nacre_anim_clip_count(const nacre_anim *a) { return a ? a->rig.clip_count : 0; }
const char *nacre_anim_clip_name(const nacre_anim *a, uint32_t c) { return a && c < a->rig.clip_count ? a->rig.clips[c].name : ""; }
double nacre_anim_clip_start(const nacre_anim *a, uint32_t c) { return a && c < a->rig.clip_count ? a->rig.clips[c].start : 0; }
double nacre_anim_clip_end(const nacre_anim *a, uint32_t c) { return a && c < a->rig.clip_count ? a->rig.clips[c].end : 0; }

static float dist3(const float *a, const float *b)
{
    return sqrtf((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

typedef struct dir_edge {
    uint32_t a, b, tri;
} dir_edge;

static int edge_cmp(const void *x, const void *y)
{
    const dir_edge *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    if (p->b != q->b) return p->b < q->b ? -1 : 1;
    return 0;
}

/* Barycentric weights of p in the light-map UVs of (A, B, C); false where degenerate. */
static bool lm_bary(const nacre_vertex *A, const nacre_vertex *B, const nacre_vertex *C, const float *p, double w[3])
{
    double x1 = (double)B->lm_uv[0] - A->lm_uv[0], y1 = (double)B->lm_uv[1] - A->lm_uv[1];
    double x2 = (double)C->lm_uv[0] - A->lm_uv[0], y2 = (double)C->lm_uv[1] - A->lm_uv[1];
    double det = x1 * y2 - x2 * y1, px = (double)p[0] - A->lm_uv[0], py = (double)p[1] - A->lm_uv[1];
    if (!(fabs(det) > 0)) return false;
    w[1] = (px * y2 - x2 * py) / det, w[2] = (x1 * py - px * y1) / det, w[0] = 1 - w[1] - w[2];
    return isfinite(w[0]) && isfinite(w[1]) && isfinite(w[2]);
}

/* Skirt vertex s of the quad {ia, ib, v + 1, ia, v + 1, v} (uv_skirt.c), own edge vertex `own`:
 * the blend of a triangle with directed edge ia -> ib that gives its rest position, else a copy
 * of `own`. */
static bool find_skirt(const nacre_mesh *m, const dir_edge *e, size_t ne, uint32_t ia, uint32_t ib, uint32_t s,
                       uint32_t own, float tol, skirt_src *out)
{
    const nacre_vertex *sv = &m->vertices[s];
    dir_edge key = {ia, ib, 0};
    const dir_edge *hit = bsearch(&key, e, ne, sizeof *e, edge_cmp);
    while (hit && hit > e && edge_cmp(hit - 1, &key) == 0) hit--;
    for (; hit && hit < e + ne && edge_cmp(hit, &key) == 0; hit++) {
        const uint32_t *t = &m->indices[3 * (size_t)hit->tri];
        const uint32_t ic = t[0] != ia && t[0] != ib ? t[0] : t[1] != ia && t[1] != ib ? t[1] : t[2];
        double w[3];
        if (!lm_bary(&m->vertices[ia], &m->vertices[ib], &m->vertices[ic], sv->lm_uv, w)) continue;
        float p[3];
        for (int k = 0; k < 3; k++)
            p[k] = (float)(w[0] * m->vertices[ia].position[k] + w[1] * m->vertices[ib].position[k] +
                           w[2] * m->vertices[ic].position[k]);
        if (dist3(p, sv->position) <= tol) {
            *out = (skirt_src){{ia, ib, ic}, {(float)w[0], (float)w[1], (float)w[2]}};
            return true;
        }
    }
    if (dist3(m->vertices[own].position, sv->position) <= tol) {
        *out = (skirt_src){{own, own, own}, {1, 0, 0}};
        return true;
    }
    return false;
}

/* The map from mesh vertices to the file's (rest pose io), and the skirts' sources. */
static nacre_result build_map(nacre_anim *a, const nacre_mesh *m, const nacre_io_mesh *io, const char *path,
                              nacre_error *err)
{
    const float extent = dist3(m->bounds_min, m->bounds_max), tol = 1e-4f * (extent > 0 ? extent : 1);
    /* uv_skirt.c appends the skirts' vertices after all the others */
    const uint32_t skirts = nacre_mesh_skirt_vertex_count(m);
    if (skirts > m->vertex_count)
        return NACRE_ERR(err, NACRE_ERROR_MESH, "%s: more light-map skirts than vertices", path);
    const uint32_t tri_vertices = m->vertex_count - skirts;
    a->vertex_count = m->vertex_count, a->tri_vertices = tri_vertices;
    a->src = malloc(sizeof *a->src * (tri_vertices ? tri_vertices : 1));
    a->skirt = malloc(sizeof *a->skirt * (skirts ? skirts : 1));
    a->rest_tangent = malloc(sizeof(float) * 4 * (m->vertex_count ? m->vertex_count : 1));
    dir_edge *e = malloc(sizeof *e * (m->index_count ? m->index_count : 1));
    if (!a->src || !a->skirt || !a->rest_tangent || !e) {
        free(e);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory matching the animation to the mesh", path);
    }
    for (uint32_t v = 0; v < m->vertex_count; v++) memcpy(&a->rest_tangent[4 * (size_t)v], m->vertices[v].tangent, 4 * sizeof(float));
    for (uint32_t v = 0; v < tri_vertices; v++) a->src[v] = UINT32_MAX;
    for (uint32_t i = 0; i < m->index_count; i++) {
        const uint32_t v = m->indices[i], s = io->indices[i];
        if (v >= tri_vertices || s >= io->vertex_count || dist3(m->vertices[v].position, io->positions + 3 * (size_t)s) > tol)
            return free(e), NACRE_ERR(err, NACRE_ERROR_MESH,
                                      "%s: the mesh's triangle corner %u is not the file's (was the mesh made from another file?)",
                                      path, i);
        a->src[v] = s;
        e[i] = (dir_edge){v, m->indices[i - i % 3 + (i % 3 + 1) % 3], i / 3};
    }
    qsort(e, m->index_count, sizeof *e, edge_cmp);
    for (uint32_t k = m->index_count; k + 6 <= m->lm_index_count; k += 6) {
        const uint32_t ia = m->indices[k], ib = m->indices[k + 1], v1 = m->indices[k + 2], v0 = m->indices[k + 5];
        if (v0 < tri_vertices || v1 < tri_vertices || v0 >= m->vertex_count || v1 >= m->vertex_count ||
            !find_skirt(m, e, m->index_count, ia, ib, v0, ia, tol, &a->skirt[v0 - tri_vertices]) ||
            !find_skirt(m, e, m->index_count, ia, ib, v1, ib, tol, &a->skirt[v1 - tri_vertices])) {
            free(e);
            return NACRE_ERR(err, NACRE_ERROR_MESH, "%s: light-map skirt %u does not extend a triangle of the mesh", path,
                             (k - m->index_count) / 6);
        }
    }
    free(e);
    return NACRE_OK;
}

/* A scene object's pose placed as the scene placed its mesh (mesh_xform.c). */
static void place_io(const nacre_anim *a, nacre_io_mesh *io)
{
    if (!a->placed) return;
    for (uint32_t v = 0; v < io->vertex_count; v++) {
        float t[4] = {1, 0, 0, 1}, *tan = io->tangents ? io->tangents + 4 * (size_t)v : t;
        nacre_xform_vertex(a->placement, io->positions + 3 * (size_t)v, io->normals + 3 * (size_t)v, tan);
    }
}

nacre_result nacre_anim_load(const char *path, const nacre_mesh *mesh, nacre_anim **out, nacre_error *err)
{
    return nacre_anim_load_part(path, mesh, -2, NULL, out, err);
}

nacre_result nacre_anim_load_part(const char *path, const nacre_mesh *mesh, int material, const double placement[16],
                                  nacre_anim **out, nacre_error *err)
{
    if (!out || !mesh) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_anim_load: no mesh or output");
    *out = NULL;
    nacre_anim *a = calloc(1, sizeof *a);
    if (!a) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    a->refs = 1;
    char msg[NACRE_ERROR_MESSAGE_MAX];
    if (placement) a->placed = true, memcpy(a->placement, placement, sizeof a->placement);
    if (nacre_io_gltf_rig_load_group(path, material < -1 ? NACRE_IO_ALL_MATERIALS : material, &a->rig, msg, sizeof msg) != 0) {
        free(a);
        return NACRE_ERR(err, NACRE_ERROR_MESH, "%s", msg);
    }
    nacre_result r = NACRE_OK;
    if (a->rig.index_count != mesh->index_count)
        r = NACRE_ERR(err, NACRE_ERROR_MESH, "%s: the mesh has %u triangles and the file %u: not the mesh of this file", path,
                      mesh->index_count / 3, a->rig.index_count / 3);
    size_t nw = 0;
    for (uint32_t i = 0; i < a->rig.node_count; i++) nw += a->rig.rest[i].weight_count;
    a->pose = malloc(sizeof *a->pose * (a->rig.node_count ? a->rig.node_count : 1));
    a->weights = malloc(sizeof *a->weights * (nw ? nw : 1));
    if (r == NACRE_OK && (!a->pose || !a->weights)) r = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "%s: out of memory", path);
    nacre_io_mesh io = {0};
    if (r == NACRE_OK && nacre_io_gltf_rig_pose(&a->rig, a->rig.rest, &io, msg, sizeof msg) != 0)
        r = NACRE_ERR(err, NACRE_ERROR_MESH, "%s: %s", path, msg);
    if (r == NACRE_OK) place_io(a, &io);
    if (r == NACRE_OK) r = build_map(a, mesh, &io, path, err);
    nacre_io_mesh_free(&io);
    if (r != NACRE_OK) {
        nacre_anim_destroy(a);
        return r;
    }
    *out = a;
    return NACRE_OK;
}

static void normalize3(float *v)
{
    float n = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (n > 0)
        for (int k = 0; k < 3; k++) v[k] /= n;
}

/* The rest pose with clip c's channels at t (anim_internal.h). */
void nacre_anim_sample_pose(nacre_anim *a, uint32_t c, double t)
{
    float *w = a->weights;
    for (uint32_t i = 0; i < a->rig.node_count; i++) {
        a->pose[i] = a->rig.rest[i];
        a->pose[i].weights = w;
        memcpy(w, a->rig.rest[i].weights, a->rig.rest[i].weight_count * sizeof *w);
        w += a->rig.rest[i].weight_count;
    }
    const nacre_io_gltf_clip *clip = &a->rig.clips[c];
    for (uint32_t k = 0; k < clip->channel_count; k++) {
        const nacre_io_gltf_channel *ch = &clip->channels[k];
        nacre_io_gltf_node_pose *p = &a->pose[ch->node];
        float *dst = ch->path == NACRE_IO_PATH_TRANSLATION ? p->t
                     : ch->path == NACRE_IO_PATH_ROTATION  ? p->r
                     : ch->path == NACRE_IO_PATH_SCALE     ? p->s
                                                           : p->weights;
        nacre_anim_sample(ch, t, dst);
    }
}

nacre_result nacre_anim_pose(nacre_anim *a, uint32_t clip, double t, nacre_mesh *m, nacre_error *err)
{
    if (!a || !m || clip >= a->rig.clip_count || m->vertex_count != a->vertex_count || !isfinite(t))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "nacre_anim_pose: clip %u of %u, or not the mesh the animation was loaded for", clip,
                         a ? a->rig.clip_count : 0);
    nacre_anim_sample_pose(a, clip, t);
    char msg[NACRE_ERROR_MESSAGE_MAX];
    nacre_io_mesh io = {0};
    if (nacre_io_gltf_rig_pose(&a->rig, a->pose, &io, msg, sizeof msg) != 0)
        return NACRE_ERR(err, NACRE_ERROR_MESH, "%s", msg);
    place_io(a, &io);
    for (uint32_t v = 0; v < a->tri_vertices; v++) {
        const uint32_t s = a->src[v];
        if (s == UINT32_MAX) continue;
        nacre_vertex *o = &m->vertices[v];
        memcpy(o->position, io.positions + 3 * (size_t)s, sizeof o->position);
        memcpy(o->normal, io.normals + 3 * (size_t)s, sizeof o->normal);
        if (io.tangents) {
            memcpy(o->tangent, io.tangents + 4 * (size_t)s, sizeof o->tangent);
        } else {
            /* The rest tangent made perpendicular to the new normal (Gram-Schmidt). */
            const float *t0 = &a->rest_tangent[4 * (size_t)v];
            const float d = t0[0] * o->normal[0] + t0[1] * o->normal[1] + t0[2] * o->normal[2];
            for (int k = 0; k < 3; k++) o->tangent[k] = t0[k] - d * o->normal[k];
            normalize3(o->tangent);
            o->tangent[3] = t0[3];
        }
    }
    nacre_io_mesh_free(&io);
    for (uint32_t v = a->tri_vertices; v < a->vertex_count; v++) {
        const skirt_src *s = &a->skirt[v - a->tri_vertices];
        nacre_vertex *o = &m->vertices[v];
        for (int k = 0; k < 3; k++) {
            o->position[k] = o->normal[k] = 0;
            o->tangent[k] = 0;
        }
        for (int j = 0; j < 3; j++) {
            const nacre_vertex *q = &m->vertices[s->v[j]];
            for (int k = 0; k < 3; k++) {
                o->position[k] += s->w[j] * q->position[k];
                o->normal[k] += s->w[j] * q->normal[k];
                o->tangent[k] += s->w[j] * q->tangent[k];
            }
        }
    }
    return NACRE_OK;
}
