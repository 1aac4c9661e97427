// The rig as the GPU skin pass poses it (io.h, nacre_io_gltf_rig_gpu_*): the rig's mesh (merged,
// or one material's group) built once more in the default pose with a RigRec on the Builder, which keeps each emitted vertex's
// attributes before its morphs and skin, its deltas and its blend of palette slots; and per
// frame the palette (every mesh instance's world matrix, then its joint matrices, and its morph
// weights) from the same walk under the frame's pose, every instance whatever its materials (no
// primitive matches INT32_MIN: none is built). The walk visits instances in the same order both
// times, so the slots line up, and one palette serves every group of a file.
#include "gltf_accessor.h"
#include "gltf_model.h"
#include "io.h"
#include "io_err.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace nacre_gltf {

struct RigRec {
    // The instance being walked: its first palette slot (the node's world matrix; its joints
    // follow) and its first morph weight.
    uint32_t slot_base = 0, weight_base = 0, joint_count = 0;
    bool skinned = false;
    // The primitive being emitted, per primitive vertex, before morphs and skin.
    std::vector<double> P, N, T;
    std::vector<std::vector<double>> dP, dN, dT; // per target, 3 per vertex (empty: the target has none)
    std::vector<uint32_t> S;                     // 4 slots per vertex
    std::vector<float> W;                        // their weights
    // What came out, per merged vertex.
    std::vector<nacre_io_gltf_rig_vertex> v;
    std::vector<nacre_io_gltf_rig_delta> d;
};

namespace {

std::vector<double> target_deltas(const tinygltf::Model &m, const std::map<std::string, int> &target, const char *name,
                                  const char *where, size_t k, size_t nv)
{
    auto it = target.find(name);
    if (it == target.end()) return {};
    const std::string what = std::string(where) + " target " + std::to_string(k) + " " + name;
    return read_attr(m, it->second, what.c_str(), TINYGLTF_TYPE_VEC3, Kind::FloatOrNormalized, nv);
}

double det3(const Mat4 &M)
{
    return M[0] * (M[5] * M[10] - M[9] * M[6]) - M[4] * (M[1] * M[10] - M[9] * M[2]) + M[8] * (M[1] * M[6] - M[5] * M[2]);
}

// Morph weights an instance has: the most targets of its mesh's primitives.
uint32_t instance_targets(const tinygltf::Mesh &me)
{
    size_t n = 0;
    for (const tinygltf::Primitive &p : me.primitives) n = std::max(n, p.targets.size());
    return uint32_t(n);
}

void put_matrix(float *dst, const Mat4 &M)
{
    for (int e = 0; e < 16; e++) dst[e] = float(M[size_t(e)]);
}

} // namespace

void rig_rec_primitive(RigRec &r, const tinygltf::Model &m, const tinygltf::Primitive &p, const char *where,
                       const std::vector<double> &P, const std::vector<double> &N, const std::vector<double> &T,
                       const Deform *d)
{
    const size_t nv = P.size() / 3;
    r.P = P, r.N = N, r.T = T;
    r.dP.clear(), r.dN.clear(), r.dT.clear();
    // As apply_deform: a target's delta of an attribute the primitive lacks is not read.
    const size_t targets = d ? p.targets.size() : 0;
    for (size_t k = 0; k < targets; k++) {
        r.dP.push_back(target_deltas(m, p.targets[k], "POSITION", where, k, nv));
        r.dN.push_back(N.empty() ? std::vector<double>() : target_deltas(m, p.targets[k], "NORMAL", where, k, nv));
        r.dT.push_back(T.empty() ? std::vector<double>() : target_deltas(m, p.targets[k], "TANGENT", where, k, nv));
    }
    r.S.assign(nv * 4, 0), r.W.assign(nv * 4, 0.0f);
    const bool skinned = d && d->skinned;
    r.skinned = skinned;
    if (!skinned) {
        for (size_t i = 0; i < nv; i++) r.S[i * 4] = r.slot_base, r.W[i * 4] = 1.0f;
        return;
    }
    std::vector<std::vector<std::pair<uint32_t, double>>> inf(nv);
    skin_sets(m, p, where, nv, [&](const std::string &jw, const std::vector<double> &J, const std::vector<double> &W) {
        for (size_t i = 0; i < nv; i++)
            for (size_t c = 0; c < 4; c++) {
                const double w = W[i * 4 + c];
                if (w == 0.0) continue;
                if (J[i * 4 + c] >= double(d->joints.size()))
                    fail("%s: vertex %zu names joint %.0f of a skin of %zu", jw.c_str(), i, J[i * 4 + c], d->joints.size());
                inf[i].push_back({uint32_t(J[i * 4 + c]), w});
            }
    });
    for (size_t i = 0; i < nv; i++) {
        if (inf[i].size() > 4)
            fail("%s: vertex %zu has %zu joints of non-zero weight; the GPU skin pass blends 4", where, i, inf[i].size());
        double sum = 0;
        for (const auto &e : inf[i]) sum += e.second;
        if (!(sum > 0.0)) { // no weights: the skeleton's root space, unmoved (slot 0, the identity)
            r.S[i * 4] = 0, r.W[i * 4] = 1.0f;
            continue;
        }
        for (size_t c = 0; c < inf[i].size(); c++)
            r.S[i * 4 + c] = r.slot_base + 1 + inf[i][c].first, r.W[i * 4 + c] = float(inf[i][c].second / sum);
    }
}

void rig_rec_emit(RigRec &r, const std::vector<uint32_t> &orig, bool flat, uint32_t base)
{
    if (r.v.size() != base) fail("the GPU rig lost count of the vertices (%zu recorded, %u built)", r.v.size(), base);
    for (size_t i = 0; i < orig.size(); i++) {
        const size_t o = orig[i];
        nacre_io_gltf_rig_vertex x = {};
        for (int c = 0; c < 3; c++) x.p[c] = float(r.P[o * 3 + size_t(c)]);
        for (int c = 0; c < 3; c++) x.n[c] = r.N.empty() ? 0.0f : float(r.N[o * 3 + size_t(c)]);
        for (int c = 0; c < 4; c++) x.t[c] = r.T.empty() ? (c == 3 ? 1.0f : 0.0f) : float(r.T[o * 4 + size_t(c)]);
        for (int c = 0; c < 4; c++) x.slot[c] = r.S[o * 4 + size_t(c)], x.weight[c] = r.W[o * 4 + size_t(c)];
        x.delta_first = uint32_t(r.d.size()), x.delta_count = uint32_t(r.dP.size());
        x.weight_first = r.weight_base;
        x.flags = (r.skinned ? uint32_t(NACRE_IO_RIG_SKINNED) : 0u) | (flat ? uint32_t(NACRE_IO_RIG_FLAT) : 0u);
        for (uint32_t c = 0; flat && c < 3; c++) x.face[c] = base + uint32_t(i - i % 3) + c;
        for (size_t k = 0; k < r.dP.size(); k++) {
            nacre_io_gltf_rig_delta dl = {};
            for (int c = 0; c < 3; c++) {
                dl.p[c] = r.dP[k].empty() ? 0.0f : float(r.dP[k][o * 3 + size_t(c)]);
                dl.n[c] = r.dN[k].empty() ? 0.0f : float(r.dN[k][o * 3 + size_t(c)]);
                dl.t[c] = r.dT[k].empty() ? 0.0f : float(r.dT[k][o * 3 + size_t(c)]);
            }
            r.d.push_back(dl);
        }
        r.v.push_back(x);
    }
}

} // namespace nacre_gltf

extern "C" {

int nacre_io_gltf_rig_gpu_build(const nacre_io_gltf_rig *rig, nacre_io_gltf_rig_gpu *out, char *err, size_t errlen)
{
    if (!nacre_gltf::begin_load("nacre_io_gltf_rig_gpu_build", "(rig)", out, sizeof *out, err, errlen)) return -1;
    if (!rig || !rig->model) {
        set_err(err, errlen, "nacre_io_gltf_rig_gpu_build: no rig");
        return -1;
    }
    using namespace nacre_gltf;
    int rc = guarded("glTF GPU rig", err, errlen, [&]() {
        const tinygltf::Model &model = *static_cast<const tinygltf::Model *>(rig->model);
        nacre_gltf::RigRec rec;
        nacre_gltf::Builder b;
        b.rec = &rec;
        std::vector<uint8_t> hidden;
        uint32_t slots = 1, weights = 0;
        // each instance's slots and weights noted before its primitives are recorded
        build_merged(model, nullptr, b, rig->material, [&](int, int mi, const Mat4 &M, const Deform &d) {
            rec.slot_base = slots, rec.weight_base = weights;
            slots += 1 + uint32_t(d.skinned ? d.joints.size() : 0);
            weights += instance_targets(model.meshes[size_t(mi)]);
            hidden.push_back(det3(M) == 0.0 ? 1 : 0);
        });
        if (rec.v.size() != rig->vertex_count || b.pos.size() / 3 != rig->vertex_count)
            nacre_gltf::fail("the GPU rig has %zu vertices, the mesh %u", rec.v.size(), rig->vertex_count);
        out->vertices = static_cast<nacre_io_gltf_rig_vertex *>(std::calloc(rec.v.size() + 1, sizeof *out->vertices));
        out->deltas = static_cast<nacre_io_gltf_rig_delta *>(std::calloc(rec.d.size() + 1, sizeof *out->deltas));
        out->hidden = static_cast<uint8_t *>(std::calloc(hidden.size() + 1, 1));
        if (!out->vertices || !out->deltas || !out->hidden) throw std::bad_alloc();
        std::copy(rec.v.begin(), rec.v.end(), out->vertices);
        std::copy(rec.d.begin(), rec.d.end(), out->deltas);
        std::copy(hidden.begin(), hidden.end(), out->hidden);
        out->vertex_count = uint32_t(rec.v.size()), out->delta_count = uint32_t(rec.d.size());
        out->slot_count = slots, out->weight_count = weights;
        out->instance_count = uint32_t(hidden.size());
        out->tangents = b.all_tangents ? 1 : 0;
        return 0;
    });
    if (rc != 0) nacre_io_gltf_rig_gpu_free(out);
    return rc;
}

int nacre_io_gltf_rig_palette(const nacre_io_gltf_rig *rig, const nacre_io_gltf_rig_gpu *gpu,
                              const nacre_io_gltf_node_pose *pose, float *matrices, float *weights, char *err,
                              size_t errlen)
{
    if (!rig || !rig->model || !gpu || !pose || !matrices || (!weights && gpu->weight_count)) {
        set_err(err, errlen, "nacre_io_gltf_rig_palette: no rig, pose or output");
        return -1;
    }
    using namespace nacre_gltf;
    return guarded("glTF pose", err, errlen, [&]() {
        const tinygltf::Model &model = *static_cast<const tinygltf::Model *>(rig->model);
        const nacre_gltf::Pose p = nacre_gltf::rig_pose(rig, pose);
        put_matrix(matrices, identity());
        uint32_t slot = 1, w = 0, inst = 0;
        // the instances in the build's order; their triangles are not built (b stays empty)
        Builder none;
        build_merged(model, &p, none, INT32_MIN, [&](int ni, int mi, const Mat4 &M, const Deform &d) {
            const uint32_t n = instance_targets(model.meshes[size_t(mi)]);
            const uint32_t need = 1 + uint32_t(d.skinned ? d.joints.size() : 0);
            if (inst >= gpu->instance_count || slot + need > gpu->slot_count || w + n > gpu->weight_count)
                fail("the pose's nodes are not the GPU rig's");
            if (!d.skinned && (det3(M) == 0.0) != (gpu->hidden[inst] != 0))
                fail("the pose changes the mesh's triangles (node %d's scale %s zero): a zero scale hides a part, which "
                     "nacre does not animate", ni, gpu->hidden[inst] ? "leaves" : "goes to");
            put_matrix(matrices + 16 * size_t(slot), M);
            for (size_t j = 0; d.skinned && j < d.joints.size(); j++)
                put_matrix(matrices + 16 * (size_t(slot) + 1 + j), d.joints[j]);
            for (uint32_t k = 0; k < n; k++) weights[w + k] = k < d.weights.size() ? float(d.weights[k]) : 0.0f;
            slot += need, w += n, inst++;
        });
        return 0;
    });
}

void nacre_io_gltf_rig_gpu_free(nacre_io_gltf_rig_gpu *g)
{
    if (!g) return;
    std::free(g->vertices);
    std::free(g->deltas);
    std::free(g->hidden);
    std::memset(g, 0, sizeof *g);
}

} // extern "C"
