// A glTF file's animations behind nacre_io_gltf_rig_* (io.h): the model kept, each clip's
// channels read with every bound checked (a channel's times strictly increasing, its values as
// many as its interpolation needs, its node animatable), the rest pose of every node, and the
// merged mesh rebuilt under a pose through the same walk and primitives as nacre_io_gltf_load
// (gltf_model.cpp), so its vertices keep their order from frame to frame. Sampling is engine/anim's.
#include "gltf_accessor.h"
#include "gltf_model.h"
#include "io.h"
#include "io_err.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

namespace {

using nacre_gltf::fail;

template <typename T> T *alloc(size_t n)
{
    T *p = static_cast<T *>(std::calloc(n ? n : 1, sizeof(T)));
    if (!p) throw std::bad_alloc();
    return p;
}

float *floats(const std::vector<double> &v)
{
    float *p = alloc<float>(v.size());
    for (size_t i = 0; i < v.size(); i++) p[i] = float(v[i]);
    return p;
}

// Morph weights a node's mesh has (its first primitive's targets; glTF asks all to agree).
uint32_t target_count(const tinygltf::Model &m, const tinygltf::Node &n)
{
    if (n.mesh < 0 || size_t(n.mesh) >= m.meshes.size() || m.meshes[size_t(n.mesh)].primitives.empty()) return 0;
    return uint32_t(m.meshes[size_t(n.mesh)].primitives[0].targets.size());
}

void read_rest(const tinygltf::Model &m, nacre_io_gltf_rig *r)
{
    r->node_count = uint32_t(m.nodes.size());
    r->rest = alloc<nacre_io_gltf_node_pose>(m.nodes.size());
    for (size_t i = 0; i < m.nodes.size(); i++) {
        const tinygltf::Node &n = m.nodes[i];
        nacre_io_gltf_node_pose &p = r->rest[i];
        nacre_gltf::node_matrix(n, int(i)); // every number checked here
        p.has_matrix = !n.matrix.empty();
        const float t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
        for (int k = 0; k < 3; k++) p.t[k] = n.translation.empty() ? t[k] : float(n.translation[size_t(k)]);
        for (int k = 0; k < 4; k++) p.r[k] = n.rotation.empty() ? q[k] : float(n.rotation[size_t(k)]);
        for (int k = 0; k < 3; k++) p.s[k] = n.scale.empty() ? s[k] : float(n.scale[size_t(k)]);
        p.weight_count = target_count(m, n);
        p.weights = alloc<float>(p.weight_count);
        const std::vector<double> &w = !n.weights.empty() || n.mesh < 0 || size_t(n.mesh) >= m.meshes.size()
                                           ? n.weights
                                           : m.meshes[size_t(n.mesh)].weights;
        for (size_t k = 0; k < p.weight_count && k < w.size(); k++) p.weights[k] = float(w[k]);
    }
}

void read_channel(const tinygltf::Model &m, const tinygltf::Animation &a, size_t ai, size_t ci,
                  nacre_io_gltf_channel &o, const nacre_io_gltf_rig *r)
{
    const tinygltf::AnimationChannel &c = a.channels[ci];
    char where[96];
    snprintf(where, sizeof where, "animation %zu channel %zu", ai, ci);
    if (c.sampler < 0 || size_t(c.sampler) >= a.samplers.size()) fail("%s: sampler %d does not exist", where, c.sampler);
    if (c.target_node < 0 || size_t(c.target_node) >= m.nodes.size())
        fail("%s: target node %d does not exist", where, c.target_node);
    o.node = c.target_node;
    const nacre_io_gltf_node_pose &rest = r->rest[size_t(o.node)];
    int type = TINYGLTF_TYPE_VEC3;
    if (c.target_path == "translation") o.path = NACRE_IO_PATH_TRANSLATION, o.comps = 3;
    else if (c.target_path == "rotation") o.path = NACRE_IO_PATH_ROTATION, o.comps = 4, type = TINYGLTF_TYPE_VEC4;
    else if (c.target_path == "scale") o.path = NACRE_IO_PATH_SCALE, o.comps = 3;
    else if (c.target_path == "weights") o.path = NACRE_IO_PATH_WEIGHTS, o.comps = rest.weight_count, type = TINYGLTF_TYPE_SCALAR;
    else fail("%s: target path '%s' is not one glTF 2.0 animates", where, c.target_path.c_str());
    if (o.path != NACRE_IO_PATH_WEIGHTS && rest.has_matrix)
        fail("%s: node %d has a matrix, which glTF does not let an animation target", where, o.node);
    if (o.path == NACRE_IO_PATH_WEIGHTS && o.comps == 0)
        fail("%s: node %d has no morph targets to weigh", where, o.node);
    const tinygltf::AnimationSampler &s = a.samplers[size_t(c.sampler)];
    if (s.interpolation.empty() || s.interpolation == "LINEAR") o.interpolation = NACRE_IO_INTERP_LINEAR;
    else if (s.interpolation == "STEP") o.interpolation = NACRE_IO_INTERP_STEP;
    else if (s.interpolation == "CUBICSPLINE") o.interpolation = NACRE_IO_INTERP_CUBICSPLINE;
    else fail("%s: interpolation '%s' is not LINEAR, STEP or CUBICSPLINE", where, s.interpolation.c_str());
    const std::string win = std::string(where) + " input", wout = std::string(where) + " output";
    const std::vector<double> T = nacre_gltf::read_elements(m, s.input, win.c_str(), TINYGLTF_TYPE_SCALAR,
                                                            nacre_gltf::Kind::Float);
    const std::vector<double> V = nacre_gltf::read_elements(m, s.output, wout.c_str(), type,
                                                            o.path == NACRE_IO_PATH_ROTATION || o.path == NACRE_IO_PATH_WEIGHTS
                                                                ? nacre_gltf::Kind::FloatOrNormalized
                                                                : nacre_gltf::Kind::Float);
    for (size_t k = 1; k < T.size(); k++)
        if (!(T[k] > T[k - 1])) fail("%s: key times must increase (key %zu at %g s after %g s)", where, k, T[k], T[k - 1]);
    if (T.empty() || T[0] < 0) fail("%s: key times must start at 0 s or later", where);
    const size_t per = size_t(o.comps) * (o.interpolation == NACRE_IO_INTERP_CUBICSPLINE ? 3 : 1);
    if (V.size() != T.size() * per)
        fail("%s: %zu output numbers for %zu keys (expected %zu)", where, V.size(), T.size(), T.size() * per);
    o.key_count = uint32_t(T.size());
    o.times = floats(T);
    o.values = floats(V);
}

void read_clips(const tinygltf::Model &m, nacre_io_gltf_rig *r)
{
    r->clips = alloc<nacre_io_gltf_clip>(m.animations.size());
    for (size_t ai = 0; ai < m.animations.size(); ai++) {
        const tinygltf::Animation &a = m.animations[ai];
        nacre_io_gltf_clip &c = r->clips[ai];
        r->clip_count = uint32_t(ai + 1); // so a failure frees what this one holds
        c.name = alloc<char>(a.name.size() + 1);
        std::memcpy(c.name, a.name.c_str(), a.name.size());
        if (a.channels.empty()) fail("animation %zu has no channels", ai);
        c.channels = alloc<nacre_io_gltf_channel>(a.channels.size());
        c.start = INFINITY, c.end = 0;
        for (size_t ci = 0; ci < a.channels.size(); ci++) {
            c.channel_count = uint32_t(ci + 1);
            read_channel(m, a, ai, ci, c.channels[ci], r);
            c.start = std::fmin(c.start, c.channels[ci].times[0]);
            c.end = std::fmax(c.end, c.channels[ci].times[c.channels[ci].key_count - 1]);
        }
    }
}

} // namespace

nacre_gltf::Pose nacre_gltf::rig_pose(const nacre_io_gltf_rig *r, const nacre_io_gltf_node_pose *p)
{
    nacre_gltf::Pose pose;
    pose.trs.resize(r->node_count);
    pose.weights.resize(r->node_count);
    for (uint32_t i = 0; i < r->node_count; i++) {
        nacre_gltf::NodeTRS &o = pose.trs[i];
        o.set = !p[i].has_matrix;
        for (int k = 0; k < 3; k++) o.t[k] = p[i].t[k], o.s[k] = p[i].s[k];
        for (int k = 0; k < 4; k++) o.r[k] = p[i].r[k];
        if (p[i].weights) pose.weights[i].assign(p[i].weights, p[i].weights + p[i].weight_count);
    }
    return pose;
}

extern "C" {

int nacre_io_gltf_rig_load(const char *path, nacre_io_gltf_rig *out, char *err, size_t errlen)
{
    return nacre_io_gltf_rig_load_group(path, NACRE_IO_ALL_MATERIALS, out, err, errlen);
}

int nacre_io_gltf_rig_load_group(const char *path, int material, nacre_io_gltf_rig *out, char *err, size_t errlen)
{
    if (!nacre_gltf::begin_load("nacre_io_gltf_rig_load", path, out, sizeof *out, err, errlen)) return -1;
    out->material = material;
    int rc = nacre_gltf::guarded(path, err, errlen, [&]() {
        tinygltf::Model *model = new tinygltf::Model();
        out->model = model;
        nacre_gltf::load_model(path, *model, nullptr, nullptr);
        read_rest(*model, out);
        read_clips(*model, out);
        nacre_gltf::Builder b;
        nacre_gltf::build_merged(*model, nullptr, b, material);
        if (b.idx.empty()) nacre_gltf::fail_no_triangles(b.points_lines);
        out->vertex_count = uint32_t(b.pos.size() / 3), out->index_count = uint32_t(b.idx.size());
        return 0;
    });
    if (rc != 0) nacre_io_gltf_rig_free(out);
    return rc;
}

int nacre_io_gltf_rig_pose(const nacre_io_gltf_rig *rig, const nacre_io_gltf_node_pose *pose, nacre_io_mesh *out,
                           char *err, size_t errlen)
{
    if (!nacre_gltf::begin_load("nacre_io_gltf_rig_pose", "(rig)", out, sizeof *out, err, errlen)) return -1;
    if (!rig || !rig->model || !pose) {
        set_err(err, errlen, "nacre_io_gltf_rig_pose: no rig or pose");
        return -1;
    }
    return nacre_gltf::guarded("glTF pose", err, errlen, [&]() {
        const nacre_gltf::Pose p = nacre_gltf::rig_pose(rig, pose);
        nacre_gltf::Builder b;
        nacre_gltf::build_merged(*static_cast<const tinygltf::Model *>(rig->model), &p, b, rig->material);
        if (b.pos.size() / 3 != rig->vertex_count || b.idx.size() != rig->index_count)
            fail("the pose changes the mesh's triangles (%zu vertices, %u at rest): a zero scale hides a part, which "
                 "nacre does not animate", b.pos.size() / 3, rig->vertex_count);
        nacre_gltf::to_io_mesh(b, out);
        return 0;
    });
}

void nacre_io_gltf_rig_free(nacre_io_gltf_rig *r)
{
    if (!r) return;
    delete static_cast<tinygltf::Model *>(r->model);
    for (uint32_t i = 0; r->rest && i < r->node_count; i++) std::free(r->rest[i].weights);
    for (uint32_t i = 0; r->clips && i < r->clip_count; i++) {
        for (uint32_t c = 0; r->clips[i].channels && c < r->clips[i].channel_count; c++) {
            std::free(r->clips[i].channels[c].times);
            std::free(r->clips[i].channels[c].values);
        }
        std::free(r->clips[i].channels);
        std::free(r->clips[i].name);
    }
    std::free(r->rest);
    std::free(r->clips);
    std::memset(r, 0, sizeof *r);
}

} // extern "C"
