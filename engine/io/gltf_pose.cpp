// A mesh instance's pose (gltf_model.h): its morph weights and skin, and both applied to one
// primitive's attributes before the node transform. The default pose is the file's own: the
// weights of the node (else of the mesh, else 0) and the joints at their nodes' transforms as the
// file gives them, not the first frame of an animation, so a still render shows what the file
// says when nothing plays (as glTF viewers do); a joint left at its bind pose leaves its vertices
// where they are. The rig (gltf_rig.cpp) passes a pose with an animation's values instead.
#include "gltf_model.h"
#include "gltf_accessor.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace nacre_gltf {

namespace {

void check_finite(const std::vector<double> &v, const char *what, int idx)
{
    for (double x : v)
        if (!std::isfinite(x)) fail("%s %d: weights must be finite numbers", what, idx);
}

// The joint matrices of skin si: world of each joint times its inverse bind matrix (identity
// where the skin gives none).
std::vector<Mat4> joint_matrices(const tinygltf::Model &m, int si, const std::vector<Mat4> &worlds)
{
    if (si < 0 || size_t(si) >= m.skins.size()) fail("skin %d does not exist", si);
    const tinygltf::Skin &s = m.skins[size_t(si)];
    if (s.joints.empty()) fail("skin %d has no joints", si);
    std::vector<double> ibm;
    if (s.inverseBindMatrices >= 0) {
        char what[64];
        snprintf(what, sizeof what, "skin %d inverseBindMatrices", si);
        ibm = read_elements(m, s.inverseBindMatrices, what, TINYGLTF_TYPE_MAT4, Kind::Float);
        if (ibm.size() < s.joints.size() * 16)
            fail("skin %d: %zu inverse bind matrices for %zu joints", si, ibm.size() / 16, s.joints.size());
    }
    std::vector<Mat4> J(s.joints.size());
    for (size_t j = 0; j < s.joints.size(); j++) {
        const int node = s.joints[j];
        if (node < 0 || size_t(node) >= worlds.size()) fail("skin %d: joint %zu is node %d, which does not exist", si, j, node);
        Mat4 inv = identity();
        if (!ibm.empty()) std::copy(ibm.begin() + long(j * 16), ibm.begin() + long(j * 16 + 16), inv.begin());
        J[j] = mul(worlds[size_t(node)], inv);
    }
    return J;
}

// Adds w times target attribute `name` (VEC3 deltas) to A (stride comps, first 3 components).
void add_target(const tinygltf::Model &m, const std::map<std::string, int> &target, const char *name, double w,
                const std::string &where, int k, std::vector<double> &A, size_t comps)
{
    auto it = target.find(name);
    if (it == target.end() || A.empty()) return;
    const size_t nv = A.size() / comps;
    const std::string what = where + " target " + std::to_string(k) + " " + name;
    const std::vector<double> D = read_attr(m, it->second, what.c_str(), TINYGLTF_TYPE_VEC3, Kind::FloatOrNormalized, nv);
    for (size_t i = 0; i < nv; i++)
        for (size_t c = 0; c < 3; c++) A[i * comps + c] += w * D[i * 3 + c];
}

} // namespace

void skin_sets(const tinygltf::Model &m, const tinygltf::Primitive &p, const char *where, size_t nv,
               const std::function<void(const std::string &js, const std::vector<double> &J,
                                        const std::vector<double> &W)> &fn)
{
    for (int set = 0;; set++) {
        const std::string js = "JOINTS_" + std::to_string(set), ws = "WEIGHTS_" + std::to_string(set);
        auto ji = p.attributes.find(js), wi = p.attributes.find(ws);
        if (ji == p.attributes.end() && wi == p.attributes.end()) break;
        if (ji == p.attributes.end() || wi == p.attributes.end())
            fail("%s: %s without %s", where, ji == p.attributes.end() ? ws.c_str() : js.c_str(),
                 ji == p.attributes.end() ? js.c_str() : ws.c_str());
        const std::string jw = std::string(where) + " " + js, ww = std::string(where) + " " + ws;
        const std::vector<double> J = read_attr(m, ji->second, jw.c_str(), TINYGLTF_TYPE_VEC4, Kind::Index, nv);
        const std::vector<double> W = read_attr(m, wi->second, ww.c_str(), TINYGLTF_TYPE_VEC4, Kind::FloatOrNormalized, nv);
        fn(jw, J, W);
    }
}

Deform deform_for(const tinygltf::Model &m, int node, int mesh, const std::vector<Mat4> &worlds, const Pose *pose)
{
    Deform d;
    const tinygltf::Mesh &me = m.meshes[size_t(mesh)];
    const tinygltf::Node *n = node >= 0 ? &m.nodes[size_t(node)] : nullptr;
    if (pose && node >= 0 && size_t(node) < pose->weights.size() && !pose->weights[size_t(node)].empty())
        d.weights = pose->weights[size_t(node)];
    else if (n && !n->weights.empty())
        d.weights = n->weights;
    else
        d.weights = me.weights;
    check_finite(d.weights, node >= 0 ? "node" : "mesh", node >= 0 ? node : mesh);
    if (n && n->skin >= 0) {
        if (size_t(n->skin) >= m.skins.size()) fail("node %d: skin %d does not exist", node, n->skin);
        if (worlds.size() != m.nodes.size()) fail("node %d: skin %d without the node transforms", node, n->skin);
        d.joints = joint_matrices(m, n->skin, worlds);
        d.skinned = true;
    }
    return d;
}

bool apply_deform(const tinygltf::Model &m, const tinygltf::Primitive &p, const Deform &d, const char *where,
                  std::vector<double> &P, std::vector<double> &N, std::vector<double> &T)
{
    // Morph targets (glTF 2.0, 3.7.2.2): each attribute plus the weighted sum of its deltas;
    // a weight past the targets is ignored, a target without one weighs 0.
    for (size_t k = 0; k < p.targets.size() && k < d.weights.size(); k++) {
        const double w = d.weights[k];
        if (w == 0.0) continue;
        add_target(m, p.targets[k], "POSITION", w, where, int(k), P, 3);
        add_target(m, p.targets[k], "NORMAL", w, where, int(k), N, 3);
        add_target(m, p.targets[k], "TANGENT", w, where, int(k), T, 4);
    }
    if (!d.skinned) return false;
    const size_t nv = P.size() / 3;
    // Skins (3.7.3): each vertex by the weighted sum of its joints' matrices, over every
    // JOINTS_n / WEIGHTS_n set the primitive has.
    std::vector<double> S(nv * 16, 0.0), wsum(nv, 0.0);
    skin_sets(m, p, where, nv, [&](const std::string &jw, const std::vector<double> &J, const std::vector<double> &W) {
        for (size_t i = 0; i < nv; i++)
            for (size_t c = 0; c < 4; c++) {
                const double w = W[i * 4 + c];
                if (w == 0.0) continue;
                if (J[i * 4 + c] >= double(d.joints.size()))
                    fail("%s: vertex %zu names joint %.0f of a skin of %zu", jw.c_str(), i, J[i * 4 + c], d.joints.size());
                const Mat4 &Mj = d.joints[size_t(J[i * 4 + c])];
                for (size_t e = 0; e < 16; e++) S[i * 16 + e] += w * Mj[e];
                wsum[i] += w;
            }
    });
    for (size_t i = 0; i < nv; i++) {
        double *s = &S[i * 16];
        // Weights should sum to 1; where they do not, they are scaled to; none at all: the
        // vertex stays in the skeleton's root space, unmoved.
        if (!(wsum[i] > 0.0)) {
            for (int e = 0; e < 16; e++) s[e] = e % 5 == 0 ? 1.0 : 0.0;
        } else
            for (int e = 0; e < 16; e++) s[e] /= wsum[i];
        double *q = &P[i * 3], o[3];
        for (int r = 0; r < 3; r++) o[r] = s[r] * q[0] + s[4 + r] * q[1] + s[8 + r] * q[2] + s[12 + r];
        for (int r = 0; r < 3; r++) q[r] = o[r];
        // Normals by the cofactor (det x inverse transpose, normalised later), tangents by the 3x3.
        if (!N.empty()) {
            const double *a = s;
            double cof[9] = {a[5] * a[10] - a[6] * a[9], a[6] * a[8] - a[4] * a[10], a[4] * a[9] - a[5] * a[8],
                             a[9] * a[2] - a[10] * a[1], a[10] * a[0] - a[8] * a[2], a[8] * a[1] - a[9] * a[0],
                             a[1] * a[6] - a[2] * a[5], a[2] * a[4] - a[0] * a[6], a[0] * a[5] - a[1] * a[4]};
            double *nn = &N[i * 3];
            for (int r = 0; r < 3; r++) o[r] = cof[r] * nn[0] + cof[3 + r] * nn[1] + cof[6 + r] * nn[2];
            for (int r = 0; r < 3; r++) nn[r] = o[r];
        }
        if (!T.empty()) {
            double *t = &T[i * 4];
            for (int r = 0; r < 3; r++) o[r] = s[r] * t[0] + s[4 + r] * t[1] + s[8 + r] * t[2];
            for (int r = 0; r < 3; r++) t[r] = o[r];
        }
    }
    return true;
}

} // namespace nacre_gltf
