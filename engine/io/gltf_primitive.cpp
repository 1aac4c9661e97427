// One glTF primitive's triangles appended to a Builder (gltf_model.h), as glTF 2.0 defines them:
// lists, strips and fans, flat normals where NORMAL is absent, quantized and sparse accessors
// (gltf_accessor.cpp), COLOR_0, Draco (gltf_draco.cpp), the node transform applied with its
// inverse transpose for normals and the winding kept counter-clockwise under a mirror.
#include "gltf_model.h"
#include "gltf_accessor.h"
#include "gltf_draco.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace nacre_gltf {

namespace {

// The primitive's triangles as index triples: lists as they are, strips and fans by the spec's
// rules (glTF 2.0, 3.7.2.1: strip triangle i is {v_i, v_{i+1+i%2}, v_{i+2-i%2}}, fan triangle i is
// {v_{i+1}, v_{i+2}, v_0}), triangles that repeat a vertex (a strip's restarts) dropped.
std::vector<uint32_t> triangulate(const std::vector<uint32_t> &L, int mode, const char *where)
{
    std::vector<uint32_t> T;
    const size_t n = L.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0) fail("%s: %zu indices is not a whole number of triangles", where, n);
        T = L;
        return T;
    }
    if (n < 3) return T;
    T.reserve(3 * (n - 2));
    for (size_t i = 0; i + 2 < n; i++) {
        uint32_t a, b, c;
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
            a = L[i], b = L[i + 1 + i % 2], c = L[i + 2 - i % 2];
        else
            a = L[i + 1], b = L[i + 2], c = L[0];
        if (a == b || b == c || a == c) continue;
        T.push_back(a), T.push_back(b), T.push_back(c);
    }
    return T;
}

// Every triangle corner made its own vertex, so that flat normals (glTF 2.0, 3.7.2.1: "When
// normals are not specified, client implementations MUST calculate flat normals") can differ per
// face; N gets each face's normal in the primitive's own space (the node transform follows).
void split_flat(std::vector<uint32_t> &I, std::vector<std::vector<double> *> attrs, const std::vector<size_t> &comps,
                const std::vector<double> &P, std::vector<double> &N, std::vector<double> &Pout)
{
    const size_t nc = I.size();
    Pout.resize(nc * 3);
    N.resize(nc * 3);
    for (size_t k = 0; k < attrs.size(); k++) {
        std::vector<double> &a = *attrs[k];
        if (a.empty()) continue;
        std::vector<double> o(nc * comps[k]);
        for (size_t i = 0; i < nc; i++)
            for (size_t c = 0; c < comps[k]; c++) o[i * comps[k] + c] = a[size_t(I[i]) * comps[k] + c];
        a.swap(o);
    }
    for (size_t t = 0; t < nc; t += 3) {
        const double *p0 = &P[size_t(I[t]) * 3], *p1 = &P[size_t(I[t + 1]) * 3], *p2 = &P[size_t(I[t + 2]) * 3];
        double e1[3], e2[3], n[3];
        for (int r = 0; r < 3; r++) e1[r] = p1[r] - p0[r], e2[r] = p2[r] - p0[r];
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (size_t j = 0; j < 3; j++)
            for (int r = 0; r < 3; r++) {
                Pout[(t + j) * 3 + size_t(r)] = P[size_t(I[t + j]) * 3 + size_t(r)];
                // A face without area gets none; mesh.c then leaves that vertex its fallback.
                N[(t + j) * 3 + size_t(r)] = len > 0.0 && std::isfinite(len) ? n[r] / len : 0.0;
            }
    }
    for (size_t i = 0; i < nc; i++) I[i] = uint32_t(i);
}

bool uses_quantization(const tinygltf::Model &m)
{
    for (const std::string &e : m.extensionsUsed)
        if (e == "KHR_mesh_quantization") return true;
    for (const std::string &e : m.extensionsRequired)
        if (e == "KHR_mesh_quantization") return true;
    return false;
}

// The triangles of one primitive's attributes (any of UV, N, T, UV1, C may be empty; C has
// col_comps per vertex) and indices L under world transform M, appended to b.
void emit_primitive(std::vector<double> &P, std::vector<double> &UV, std::vector<double> &N, std::vector<double> &T,
                    std::vector<double> &UV1, std::vector<double> &C, size_t col_comps, const std::vector<uint32_t> &L,
                    int mode, const char *where, const Mat4 &M, Builder &b)
{
    std::vector<uint32_t> I = triangulate(L, mode, where);
    if (I.empty()) return;
    size_t n_out = P.size() / 3;
    const bool flat = N.empty();
    std::vector<uint32_t> orig; // each emitted vertex's primitive vertex, for b.rec
    if (b.rec) orig = flat ? I : std::vector<uint32_t>();
    if (flat) {
        std::vector<double> P2;
        split_flat(I, {&UV, &UV1, &T, &C}, {2, 2, 4, col_comps}, P, N, P2);
        P.swap(P2);
        n_out = P.size() / 3;
    }
    // Upper 3x3, its determinant and inverse-transpose (for normals).
    double a[9];
    for (int c = 0; c < 3; c++)
        for (int r = 0; r < 3; r++) a[c * 3 + r] = M[size_t(c * 4 + r)];
    const double det = a[0] * (a[4] * a[8] - a[7] * a[5]) - a[3] * (a[1] * a[8] - a[7] * a[2]) +
                       a[6] * (a[1] * a[5] - a[4] * a[2]);
    if (!std::isfinite(det)) fail("%s: node transform is not finite", where);
    if (det == 0.0) return; // a zero scale hides the mesh: it has no area to cover
    // The cofactor matrix is det * inverse-transpose; its columns are the cross products of
    // the columns of a. The det factor cancels when normals are normalised (up to its sign).
    const double *c0 = a, *c1 = a + 3, *c2 = a + 6;
    double cof[9];
    auto cross = [](const double *x, const double *y, double *o) {
        o[0] = x[1] * y[2] - x[2] * y[1];
        o[1] = x[2] * y[0] - x[0] * y[2];
        o[2] = x[0] * y[1] - x[1] * y[0];
    };
    cross(c1, c2, cof);
    cross(c2, c0, cof + 3);
    cross(c0, c1, cof + 6);
    const double sgn = det < 0.0 ? -1.0 : 1.0;

    if (b.pos.size() / 3 + n_out > 0xffffffffu || b.idx.size() + I.size() > 0xffffffffu)
        fail("%s: the merged mesh would exceed 2^32 vertices or indices", where);
    const uint32_t base = uint32_t(b.pos.size() / 3);
    if (T.empty()) b.all_tangents = false;
    if (UV1.empty()) b.all_uv1 = false;
    else b.any_uv1 = true;
    if (!C.empty()) b.any_color = true;
    if (UV.empty()) b.any_uv0_missing = true;
    for (size_t i = 0; i < n_out; i++) {
        const double *q = &P[i * 3];
        double out[3];
        for (int r = 0; r < 3; r++)
            out[r] = M[size_t(r)] * q[0] + M[size_t(4 + r)] * q[1] + M[size_t(8 + r)] * q[2] +
                     M[size_t(12 + r)];
        for (int r = 0; r < 3; r++) {
            if (!std::isfinite(out[r]) || std::fabs(out[r]) > double(std::numeric_limits<float>::max()))
                fail("%s: POSITION %zu is not finite after the node transform", where, i);
            b.pos.push_back(float(out[r]));
        }
        // TEXCOORD_0 absent: 0 here, marked, and made in engine/mesh (nacre_mesh.uv0_generated).
        b.uv.push_back(UV.empty() ? 0.0f : float(UV[i * 2]));
        b.uv.push_back(UV.empty() ? 0.0f : float(UV[i * 2 + 1]));
        b.uv0_missing.push_back(UV.empty() ? 1 : 0);
        for (size_t c = 0; c < 4; c++)
            b.col.push_back(C.empty() || c >= col_comps ? 1.0f : float(C[i * col_comps + c]));
        // NaN marks the vertices of primitives without TEXCOORD_1 (nacre_io_mesh.uvs1)
        b.uv1.push_back(UV1.empty() ? std::nanf("") : float(UV1[i * 2]));
        b.uv1.push_back(UV1.empty() ? std::nanf("") : float(UV1[i * 2 + 1]));
        double n[3] = {0, 0, 0}, t[4] = {0, 0, 0, 1};
        {
            const double *s = &N[i * 3];
            for (int r = 0; r < 3; r++)
                n[r] = sgn * (cof[r] * s[0] + cof[3 + r] * s[1] + cof[6 + r] * s[2]);
            double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (int r = 0; r < 3; r++) n[r] = len > 0.0 && std::isfinite(len) ? n[r] / len : 0.0;
        }
        if (!T.empty()) {
            const double *s = &T[i * 4];
            for (int r = 0; r < 3; r++) t[r] = a[r] * s[0] + a[3 + r] * s[1] + a[6 + r] * s[2];
            double len = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
            for (int r = 0; r < 3; r++) t[r] = len > 0.0 && std::isfinite(len) ? t[r] / len : 0.0;
            t[3] = (s[3] < 0.0 ? -1.0 : 1.0) * sgn; // a mirroring transform flips handedness
        }
        for (int r = 0; r < 3; r++) b.nrm.push_back(float(n[r]));
        for (int r = 0; r < 4; r++) b.tan.push_back(float(t[r]));
    }
    if (b.rec) {
        if (!flat)
            for (size_t i = 0; i < n_out; i++) orig.push_back(uint32_t(i));
        rig_rec_emit(*b.rec, orig, flat, base);
    }
    for (size_t i = 0; i < I.size(); i += 3) {
        // A mirroring transform turns the winding inside out; swap to keep front faces CCW.
        b.idx.push_back(base + I[i]);
        b.idx.push_back(base + I[det < 0.0 ? i + 2 : i + 1]);
        b.idx.push_back(base + I[det < 0.0 ? i + 1 : i + 2]);
    }
}

#ifdef NACRE_HAVE_DRACO
// A Draco primitive: its decoded attributes and faces through emit_primitive.
void add_draco(const tinygltf::Model &m, const tinygltf::Value &ext, int mode, const char *where, const Mat4 &M,
               Builder &b)
{
    DracoPrimitive d;
    draco_decode(m, ext, where, d);
    auto take = [&](const char *name, int want) {
        auto it = d.attrs.find(name);
        if (it == d.attrs.end()) return std::vector<double>();
        if (d.comps[name] != want && !(want == 4 && d.comps[name] == 3 && std::strcmp(name, "COLOR_0") == 0))
            fail("%s: Draco attribute %s has %d components, expected %d", where, name, d.comps[name], want);
        return it->second;
    };
    std::vector<double> P = take("POSITION", 3), UV = take("TEXCOORD_0", 2), N = take("NORMAL", 3),
                        T = take("TANGENT", 4), UV1 = take("TEXCOORD_1", 2), C = take("COLOR_0", 4);
    if (P.empty()) fail("%s: the Draco data has no POSITION", where);
    const size_t col_comps = C.empty() ? 4 : size_t(d.comps["COLOR_0"]);
    // Draco decodes to a triangle list whatever the primitive's mode was when encoded.
    (void)mode;
    if (b.rec) rig_rec_primitive(*b.rec, m, tinygltf::Primitive(), where, P, N, T, nullptr);
    emit_primitive(P, UV, N, T, UV1, C, col_comps, d.indices, TINYGLTF_MODE_TRIANGLES, where, M, b);
}
#endif

} // namespace

void add_primitive(const tinygltf::Model &m, int mi, int pi, const Mat4 &M, Builder &b, const Deform *d)
{
    const tinygltf::Primitive &p = m.meshes[size_t(mi)].primitives[size_t(pi)];
    const int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    const std::string &mname = m.meshes[size_t(mi)].name;
    char where[256];
    snprintf(where, sizeof where, "mesh %d%s%s%s primitive %d", mi, mname.empty() ? "" : " ('",
             mname.c_str(), mname.empty() ? "" : "')", pi);
    if (mode < 0 || mode > TINYGLTF_MODE_TRIANGLE_FAN) fail("%s: mode %d is not a glTF primitive mode", where, mode);
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        b.points_lines++; // points and lines have no area for the layers
        return;
    }
    auto attr = [&](const char *name) {
        auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    };
    auto label = [&](const char *name) { return std::string(where) + " " + name; };

    int a_pos = attr("POSITION"), a_uv = attr("TEXCOORD_0"), a_col = attr("COLOR_0");
    int a_nrm = attr("NORMAL"), a_tan = attr("TANGENT"), a_uv1 = attr("TEXCOORD_1");
    if (a_pos < 0) fail("%s has no POSITION", where);
    // KHR_mesh_quantization: positions and UVs may be 8/16-bit integers, normals and tangents
    // normalized ones (the node transform dequantizes).
    const bool quant = uses_quantization(m);
    const Kind k_pos = quant ? Kind::Quantized : Kind::Float, k_dir = quant ? Kind::FloatOrNormalized : Kind::Float;
    const Kind k_uv = quant ? Kind::Quantized : Kind::FloatOrNormalized;

#ifdef NACRE_HAVE_DRACO
    auto draco = p.extensions.find("KHR_draco_mesh_compression");
    if (draco != p.extensions.end()) {
        add_draco(m, draco->second, mode, where, M, b);
        return;
    }
#endif
    std::vector<double> P = read_attr(m, a_pos, label("POSITION").c_str(), TINYGLTF_TYPE_VEC3, k_pos, 0);
    const size_t nv = P.size() / 3;
    std::vector<double> UV, N, T, UV1, C;
    if (a_uv >= 0) UV = read_attr(m, a_uv, label("TEXCOORD_0").c_str(), TINYGLTF_TYPE_VEC2, k_uv, nv);
    if (a_uv1 >= 0) UV1 = read_attr(m, a_uv1, label("TEXCOORD_1").c_str(), TINYGLTF_TYPE_VEC2, k_uv, nv);
    if (a_nrm >= 0) N = read_attr(m, a_nrm, label("NORMAL").c_str(), TINYGLTF_TYPE_VEC3, k_dir, nv);
    if (a_tan >= 0) T = read_attr(m, a_tan, label("TANGENT").c_str(), TINYGLTF_TYPE_VEC4, k_dir, nv);
    size_t col_comps = 4;
    if (a_col >= 0) {
        const bool vec3 = a_col < int(m.accessors.size()) && m.accessors[size_t(a_col)].type == TINYGLTF_TYPE_VEC3;
        col_comps = vec3 ? 3 : 4;
        C = read_attr(m, a_col, label("COLOR_0").c_str(), vec3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4,
                      Kind::FloatOrNormalized, nv);
    }

    std::vector<uint32_t> L;
    if (p.indices >= 0) {
        std::string what = label("indices");
        std::vector<double> X = read_elements(m, p.indices, what.c_str(), TINYGLTF_TYPE_SCALAR, Kind::Index);
        L.resize(X.size());
        for (size_t i = 0; i < X.size(); i++) {
            if (X[i] >= double(nv))
                fail("%s: index %zu is %.0f, out of range for %zu vertices", what.c_str(), i, X[i], nv);
            L[i] = uint32_t(X[i]);
        }
    } else {
        if (nv > 0xffffffffu) fail("%s has too many vertices", where);
        L.resize(nv);
        for (size_t i = 0; i < nv; i++) L[i] = uint32_t(i);
    }
    // Morph targets and skins in the primitive's own space; a skin replaces the node transform.
    if (b.rec) rig_rec_primitive(*b.rec, m, p, where, P, N, T, d);
    const bool skinned = d && apply_deform(m, p, *d, where, P, N, T);
    emit_primitive(P, UV, N, T, UV1, C, col_comps, L, mode, where, skinned ? identity() : M, b);
}

} // namespace nacre_gltf
