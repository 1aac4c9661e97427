// The glTF pieces both loaders share (gltf_model.h): opening a file through tinygltf with the
// checks a hostile file needs (and its required extensions), node transforms, the walk over the
// node tree, and the merged triangles as an io mesh (one primitive's: gltf_primitive.cpp). Everything
// tinygltf hands us is validated before it is read, because a broken file must give an error,
// never a crash.
#include "gltf_model.h"
#include "gltf_accessor.h"
#include "gltf_draco.h" // draco_prepare_json

#include <nlohmann/json.hpp>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <string>
#include <vector>

namespace nacre_gltf {

namespace {


// tinygltf quotes a failed data URI whole; keep the message to the point.
std::string shorten_data_uris(std::string s)
{
    for (size_t at = s.find("base64,"); at != std::string::npos; at = s.find("base64,", at + 1)) {
        size_t start = at + 7, end = start;
        while (end < s.size() && s[end] != ' ' && s[end] != '\n' && s[end] != '\'') end++;
        if (end - start > 16) s.replace(start, end - start, "...");
    }
    return s;
}

std::string one_line(std::string s)
{
    for (char &c : s)
        if (c == '\n' || c == '\r') c = ' ';
    while (!s.empty() && (s.back() == ' ')) s.pop_back();
    return s;
}

bool all_finite(const std::vector<double> &v)
{
    for (double x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

bool ends_with_ci(const std::string &s, const char *suffix)
{
    size_t n = std::strlen(suffix);
    if (s.size() < n) return false;
    for (size_t i = 0; i < n; i++)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - n + i])) != suffix[i]) return false;
    return true;
}

// tinygltf's own GLB check tolerates a length field that disagrees with the file; a mismatch
// means truncation or corruption, so say so plainly.
void check_glb_header(const std::string &path, long long file_size)
{
    FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) fail("cannot open the file");
    unsigned char h[12];
    size_t got = std::fread(h, 1, sizeof h, f);
    std::fclose(f);
    if (got < sizeof h) fail("too short for a .glb header (%lld bytes)", file_size);
    if (std::memcmp(h, "glTF", 4) != 0) fail("not a binary glTF (no 'glTF' magic)");
    uint32_t version = uint32_t(h[4]) | uint32_t(h[5]) << 8 | uint32_t(h[6]) << 16 | uint32_t(h[7]) << 24;
    uint32_t length = uint32_t(h[8]) | uint32_t(h[9]) << 8 | uint32_t(h[10]) << 16 | uint32_t(h[11]) << 24;
    if (version != 2) fail("binary glTF version %u; nacre reads version 2", version);
    if (length != uint64_t(file_size))
        fail("the .glb header says %u bytes but the file has %lld: truncated or corrupt", length,
             file_size);
}

// External buffers are read through these: only regular files, so a URI naming a FIFO or a
// device cannot hang the loader (tinygltf's own FileExists opens the file to test it).
bool file_exists(const std::string &path, void *)
{
    struct stat st;
    return ::stat(path.c_str(), &st) == 0;
}

bool read_regular_file(std::vector<unsigned char> *out, std::string *err, const std::string &path,
                       void *user)
{
    struct stat st;
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
        if (err) *err += "buffer '" + path + "' is not a regular file\n";
        return false;
    }
    char why[256];
    if (::stat(path.c_str(), &st) == 0 && !nacre_io::within_file_cap((unsigned long long)st.st_size, why, sizeof why)) {
        if (err) *err += "buffer '" + path + "': " + why + "\n";
        return false;
    }
    return tinygltf::ReadWholeFile(out, err, path, user);
}


// Images are not needed for geometry; skipping them keeps a missing texture from failing a load.
bool skip_image(tinygltf::Image *, const int, std::string *, std::string *, int, int,
                const unsigned char *, int, void *)
{
    return true;
}

// The extensions a file may require (glTF 2.0, 3.12: a loader that lacks one must refuse the
// file). The others are named in the refusal.
void check_required(const std::vector<std::string> &required)
{
    static const char *const known[] = {"KHR_mesh_quantization", "KHR_texture_transform", "KHR_lights_punctual",
                                        "KHR_materials_emissive_strength", "NACRE_materials_layered"};
    for (const std::string &e : required) {
        bool ok = false;
        for (const char *k : known) ok = ok || e == k;
        if (ok) continue;
#ifdef NACRE_HAVE_DRACO
        if (e == "KHR_draco_mesh_compression") continue;
#endif
        if (e == "KHR_draco_mesh_compression")
            fail("the file requires KHR_draco_mesh_compression (Draco-compressed geometry), which this nacre was "
                 "built without (it needs libdraco-dev): export it without Draco compression, or rebuild");
        fail("the file requires the glTF extension %s, which nacre does not support", e.c_str());
    }
}

// The JSON of a .gltf (all of it) or a .glb (its first chunk): [*at, *at + *len) of bytes; false
// where a .glb's chunk does not fit.
bool json_span(const std::vector<unsigned char> &bytes, bool glb, size_t *at, size_t *len)
{
    *at = 0, *len = bytes.size();
    if (!glb) return true;
    if (bytes.size() < 20) return false;
    uint32_t chunk = uint32_t(bytes[12]) | uint32_t(bytes[13]) << 8 | uint32_t(bytes[14]) << 16 | uint32_t(bytes[15]) << 24;
    if (chunk > bytes.size() - 20) return false;
    *at = 20, *len = chunk;
    return true;
}

// extensionsRequired read straight from the JSON, for a file tinygltf refused: data an extension
// compresses looks broken to tinygltf, and the extension is the real reason. Empty where the JSON
// cannot be read.
std::vector<std::string> required_in_json(const std::string &path, bool glb)
{
    std::vector<std::string> out;
    std::vector<unsigned char> bytes;
    std::string err;
    size_t at, len;
    if (!read_regular_file(&bytes, &err, path, nullptr) || !json_span(bytes, glb, &at, &len)) return out;
    nlohmann::json j = nlohmann::json::parse(bytes.begin() + long(at), bytes.begin() + long(at + len), nullptr, false);
    if (!j.is_object() || !j.contains("extensionsRequired") || !j["extensionsRequired"].is_array()) return out;
    for (const auto &e : j["extensionsRequired"])
        if (e.is_string()) out.push_back(e.get<std::string>());
    return out;
}

#ifdef NACRE_HAVE_DRACO
// A file with Draco primitives, its JSON rewritten for tinygltf (draco_prepare_json) into `out`
// (a .glb rebuilt around the new JSON chunk); false for any other file, which loads as it is.
bool draco_rewrite(const std::string &path, bool glb, std::vector<unsigned char> &out)
{
    std::vector<unsigned char> bytes;
    std::string err;
    size_t at, len;
    if (!read_regular_file(&bytes, &err, path, nullptr) || !json_span(bytes, glb, &at, &len)) return false;
    std::string text(bytes.begin() + long(at), bytes.begin() + long(at + len));
    if (text.find("KHR_draco_mesh_compression") == std::string::npos || !draco_prepare_json(text)) return false;
    if (!glb) {
        out.assign(text.begin(), text.end());
        return true;
    }
    while (text.size() % 4) text.push_back(' ');
    const size_t rest = at + len, total = 20 + text.size() + (bytes.size() - rest);
    if (total > 0xffffffffu) return false;
    out.assign(bytes.begin(), bytes.begin() + 12);
    auto put32 = [&](size_t off, uint32_t v) {
        for (int k = 0; k < 4; k++) out[off + size_t(k)] = (unsigned char)(v >> (8 * k));
    };
    put32(8, uint32_t(total));
    out.insert(out.end(), {0, 0, 0, 0, 'J', 'S', 'O', 'N'});
    put32(12, uint32_t(text.size()));
    out.insert(out.end(), text.begin(), text.end());
    out.insert(out.end(), bytes.begin() + long(rest), bytes.end());
    return true;
}
#endif

template <typename T> T *copy_out(const std::vector<T> &v)
{
    T *p = static_cast<T *>(std::malloc(v.size() * sizeof(T)));
    if (!p) throw std::bad_alloc();
    std::memcpy(p, v.data(), v.size() * sizeof(T));
    return p;
}

const NodeTRS *over_of(const Pose *pose, int ni)
{
    return pose && size_t(ni) < pose->trs.size() && pose->trs[size_t(ni)].set ? &pose->trs[size_t(ni)] : nullptr;
}

void visit(const tinygltf::Model &m, int ni, const Mat4 &parent, std::vector<char> &seen, const NodeVisit &fn,
           const Pose *pose)
{
    if (ni < 0 || size_t(ni) >= m.nodes.size()) fail("node %d does not exist", ni);
    // glTF nodes form a tree; a second visit means a cycle or a shared child.
    if (seen[size_t(ni)]) fail("node %d is reached twice: the node graph is not a tree", ni);
    seen[size_t(ni)] = 1;
    const tinygltf::Node &n = m.nodes[size_t(ni)];
    Mat4 M = mul(parent, node_matrix(n, ni, over_of(pose, ni)));
    fn(ni, n.mesh, M);
    for (int c : n.children) visit(m, c, M, seen, fn, pose);
}

} // namespace

Mat4 identity()
{
    Mat4 m{};
    m[0] = m[5] = m[10] = m[15] = 1.0;
    return m;
}

Mat4 mul(const Mat4 &a, const Mat4 &b)
{
    Mat4 r{};
    for (int c = 0; c < 4; c++)
        for (int row = 0; row < 4; row++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) s += a[k * 4 + row] * b[c * 4 + k];
            r[c * 4 + row] = s;
        }
    return r;
}

Mat4 node_matrix(const tinygltf::Node &n, int idx, const NodeTRS *over)
{
    if (over) {
        tinygltf::Node o;
        o.translation.assign(over->t, over->t + 3);
        o.rotation.assign(over->r, over->r + 4);
        o.scale.assign(over->s, over->s + 3);
        return node_matrix(o, idx);
    }
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16 || !all_finite(n.matrix))
            fail("node %d: matrix must be 16 finite numbers", idx);
        Mat4 m;
        std::copy(n.matrix.begin(), n.matrix.end(), m.begin());
        return m;
    }
    Mat4 t = identity(), r = identity(), s = identity();
    if (!n.translation.empty()) {
        if (n.translation.size() != 3 || !all_finite(n.translation))
            fail("node %d: translation must be 3 finite numbers", idx);
        t[12] = n.translation[0];
        t[13] = n.translation[1];
        t[14] = n.translation[2];
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4 || !all_finite(n.rotation))
            fail("node %d: rotation must be 4 finite numbers", idx);
        double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
        double len = std::sqrt(x * x + y * y + z * z + w * w);
        if (!(len > 0.0)) fail("node %d: rotation quaternion has zero length", idx);
        x /= len, y /= len, z /= len, w /= len;
        r[0] = 1 - 2 * (y * y + z * z), r[1] = 2 * (x * y + z * w), r[2] = 2 * (x * z - y * w);
        r[4] = 2 * (x * y - z * w), r[5] = 1 - 2 * (x * x + z * z), r[6] = 2 * (y * z + x * w);
        r[8] = 2 * (x * z + y * w), r[9] = 2 * (y * z - x * w), r[10] = 1 - 2 * (x * x + y * y);
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3 || !all_finite(n.scale))
            fail("node %d: scale must be 3 finite numbers", idx);
        s[0] = n.scale[0];
        s[5] = n.scale[1];
        s[10] = n.scale[2];
    }
    return mul(t, mul(r, s));
}


void to_io_mesh(const Builder &b, nacre_io_mesh *out)
{
    nacre_io_mesh m{};
    m.vertex_count = uint32_t(b.pos.size() / 3);
    m.index_count = uint32_t(b.idx.size());
    try {
        m.positions = copy_out(b.pos);
        m.uvs = copy_out(b.uv);
        m.indices = copy_out(b.idx);
        m.normals = copy_out(b.nrm); // given, or flat where the file has none
        if (b.any_color) m.colors = copy_out(b.col);
        if (b.any_uv0_missing) m.uv0_missing = copy_out(b.uv0_missing);
        if (b.all_tangents) m.tangents = copy_out(b.tan);
        if (b.any_uv1) m.uvs1 = copy_out(b.uv1);
    } catch (...) {
        nacre_io_mesh_free(&m);
        throw;
    }
    *out = m;
}

void load_model(const char *cpath, tinygltf::Model &model, tinygltf::LoadImageDataFunction images, void *user)
{
    const std::string path(cpath);
    struct stat st;
    if (::stat(cpath, &st) != 0) fail("cannot open: %s", std::strerror(errno));
    if (!S_ISREG(st.st_mode)) fail("not a regular file");
    if (st.st_size == 0) fail("the file is empty");
    // Before tinygltf reads it whole.
    char why[256];
    if (!nacre_io::within_file_cap((unsigned long long)st.st_size, why, sizeof why)) fail("%s", why);
    const bool glb = ends_with_ci(path, ".glb");
    if (!glb && !ends_with_ci(path, ".gltf")) fail("not a .gltf or .glb file");
    if (glb) check_glb_header(path, (long long)st.st_size);

    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(images ? images : skip_image, images ? user : nullptr);
    loader.SetFsCallbacks(tinygltf::FsCallbacks{file_exists, tinygltf::ExpandFilePath, read_regular_file,
                                                tinygltf::WriteWholeFile, nullptr});
    std::string terr, twarn;
    bool ok;
#ifdef NACRE_HAVE_DRACO
    std::vector<unsigned char> rewritten;
    if (draco_rewrite(path, glb, rewritten)) {
        const size_t slash = path.rfind('/');
        const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash);
        ok = glb ? loader.LoadBinaryFromMemory(&model, &terr, &twarn, rewritten.data(), unsigned(rewritten.size()), dir)
                 : loader.LoadASCIIFromString(&model, &terr, &twarn, reinterpret_cast<const char *>(rewritten.data()),
                                              unsigned(rewritten.size()), dir);
    } else
#endif
        ok = glb ? loader.LoadBinaryFromFile(&model, &terr, &twarn, path)
                 : loader.LoadASCIIFromFile(&model, &terr, &twarn, path);
    if (!ok) {
        check_required(required_in_json(path, glb));
        std::string why = one_line(shorten_data_uris(terr));
        fail("not a valid glTF file: %s", why.empty() ? "tinygltf gave no reason" : why.c_str());
    }
    check_required(model.extensionsRequired);
}

void fail_no_triangles(int points_lines)
{
    if (points_lines > 0)
        fail("no triangles: the file has only points or lines (%d primitive%s), and nacre draws surfaces",
             points_lines, points_lines == 1 ? "" : "s");
    fail("no triangles: nacre needs at least one triangle primitive");
}

bool begin_load(const char *fn, const char *path, void *out, size_t out_size, char *err, size_t errlen)
{
    if (!out) {
        set_err(err, errlen, "%s: null output", fn);
        return false;
    }
    std::memset(out, 0, out_size);
    if (!path || !*path) {
        set_err(err, errlen, "no glTF path given");
        return false;
    }
    return true;
}

std::vector<Mat4> world_matrices(const tinygltf::Model &m, const Pose *pose)
{
    const size_t n = m.nodes.size();
    std::vector<int> parent(n, -1);
    for (size_t i = 0; i < n; i++)
        for (int c : m.nodes[i].children) {
            if (c < 0 || size_t(c) >= n) fail("node %zu: child %d does not exist", i, c);
            if (parent[size_t(c)] >= 0) fail("node %d is reached twice: the node graph is not a tree", c);
            parent[size_t(c)] = int(i);
        }
    std::vector<Mat4> W(n);
    std::vector<char> done(n, 0);
    std::vector<int> chain;
    for (size_t i = 0; i < n; i++) {
        // Up to the first node done (or a root), then down again: no recursion on a deep chain.
        chain.clear();
        for (int j = int(i); j >= 0 && !done[size_t(j)]; j = parent[size_t(j)]) {
            if (chain.size() > n) fail("node %d is in a cycle: the node graph is not a tree", j);
            chain.push_back(j);
        }
        for (size_t k = chain.size(); k-- > 0;) {
            const int j = chain[k], p = parent[size_t(j)];
            const Mat4 L = node_matrix(m.nodes[size_t(j)], j, over_of(pose, j));
            W[size_t(j)] = p < 0 ? L : mul(W[size_t(p)], L);
            done[size_t(j)] = 1;
        }
    }
    return W;
}

void build_merged(const tinygltf::Model &model, const Pose *pose, Builder &b, int material, const InstanceVisit &before)
{
    const std::vector<Mat4> worlds = model.skins.empty() ? std::vector<Mat4>() : world_matrices(model, pose);
    walk(
        model,
        [&](int ni, int mi, const Mat4 &M) {
            if (mi < 0) return;
            if (size_t(mi) >= model.meshes.size()) fail("mesh %d does not exist", mi);
            const Deform d = deform_for(model, ni, mi, worlds, pose);
            if (before) before(ni, mi, M, d);
            const std::vector<tinygltf::Primitive> &prims = model.meshes[size_t(mi)].primitives;
            for (size_t pi = 0; pi < prims.size(); pi++)
                if (material == NACRE_IO_ALL_MATERIALS || prims[pi].material == material)
                    add_primitive(model, mi, int(pi), M, b, &d);
        },
        pose);
}

void walk(const tinygltf::Model &model, const NodeVisit &fn, const Pose *pose)
{
    Mat4 I = identity();
    std::vector<char> seen(model.nodes.size(), 0);
    if (!model.scenes.empty()) {
        int s = model.defaultScene;
        if (s < 0) s = 0;
        if (size_t(s) >= model.scenes.size()) fail("default scene %d does not exist", s);
        for (int ni : model.scenes[size_t(s)].nodes) visit(model, ni, I, seen, fn, pose);
    } else if (!model.nodes.empty()) {
        std::vector<char> child(model.nodes.size(), 0);
        for (const tinygltf::Node &n : model.nodes)
            for (int c : n.children)
                if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = 1;
        for (size_t ni = 0; ni < model.nodes.size(); ni++)
            if (!child[ni]) visit(model, int(ni), I, seen, fn, pose);
    } else {
        for (size_t mi = 0; mi < model.meshes.size(); mi++) fn(-1, int(mi), I);
    }
}

} // namespace nacre_gltf

/* Here, below gltf_io.cpp and gltf_scene.cpp, which free their meshes with it too. */
extern "C" void nacre_io_mesh_free(nacre_io_mesh *m)
{
    if (!m) return;
    std::free(m->positions);
    std::free(m->normals);
    std::free(m->uvs);
    std::free(m->uvs1);
    std::free(m->tangents);
    std::free(m->indices);
    std::free(m->colors);
    std::free(m->uv0_missing);
    std::memset(m, 0, sizeof *m);
}
