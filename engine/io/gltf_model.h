// Internal to engine/io: the glTF pieces both loaders share (gltf_model.cpp), nacre_io_gltf_load
// (gltf_io.cpp, everything merged) and nacre_io_gltf_scene_load (gltf_scene.cpp, grouped by
// material). A failed check throws nacre_gltf::Fail, as in gltf_accessor.h.
#ifndef NACRE_GLTF_MODEL_H
#define NACRE_GLTF_MODEL_H

#include "gltf_accessor.h"
#include "io.h"
#include "io_err.h"

#include <tiny_gltf.h>

#include <array>
#include <cstdint>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace nacre_gltf {

// Column-major 4x4, as glTF stores it.
using Mat4 = std::array<double, 16>;

Mat4 identity();
Mat4 mul(const Mat4 &a, const Mat4 &b);
// The local transforms and morph weights an animation gives nodes, where they override the
// file's own (gltf_rig.cpp): per node, or empty for the file's default pose.
struct NodeTRS {
    bool set = false;
    double t[3], r[4], s[3];
};
struct Pose {
    std::vector<NodeTRS> trs;
    std::vector<std::vector<double>> weights; // an empty entry: the file's default weights
};

// A rig's node poses (io.h) as a Pose (gltf_rig.cpp).
Pose rig_pose(const nacre_io_gltf_rig *r, const nacre_io_gltf_node_pose *p);
// A node's local transform (matrix, or translation * rotation * scale), every number checked;
// `over`, where set, replaces its translation, rotation and scale.
Mat4 node_matrix(const tinygltf::Node &n, int idx, const NodeTRS *over = nullptr);
// Every node's world matrix under the pose (nullptr: the file's), joints outside the scene's
// tree too. A node with two parents, or in a cycle, fails.
std::vector<Mat4> world_matrices(const tinygltf::Model &m, const Pose *pose);

// What deforms one mesh instance (gltf_pose.cpp): its morph weights (the pose's, else the
// node's, else the mesh's, else 0) and, for a node with a skin, the joint matrices (joint world
// x inverse bind matrix), which replace the node's own transform (glTF 2.0, 3.7.3.3).
struct Deform {
    std::vector<double> weights;
    std::vector<Mat4> joints;
    bool skinned = false;
};
Deform deform_for(const tinygltf::Model &m, int node, int mesh, const std::vector<Mat4> &worlds, const Pose *pose);
// The morph targets (weighted) and the skin of d applied to one primitive's attributes in place
// (P, N, T as read, T 4 per vertex); true where skinned, so the caller applies no node transform.
bool apply_deform(const tinygltf::Model &m, const tinygltf::Primitive &p, const Deform &d, const char *where,
                  std::vector<double> &P, std::vector<double> &N, std::vector<double> &T);

struct RigRec; // gltf_rig_gpu.cpp: what the GPU skin pass needs, recorded while building

// Triangles grown primitive by primitive, node transforms applied.
struct Builder {
    std::vector<float> pos, nrm, uv, uv1, tan, col;
    std::vector<uint8_t> uv0_missing;
    std::vector<uint32_t> idx;
    bool all_tangents = true, all_uv1 = true, any_uv1 = false, any_color = false, any_uv0_missing = false;
    int points_lines = 0; // primitives of points or lines passed over
    RigRec *rec = nullptr; // set by nacre_io_gltf_rig_gpu_build alone
};

// The GPU skin pass's record (gltf_rig_gpu.cpp), fed by add_primitive: rig_rec_primitive with a
// primitive's attributes before its morphs and skin (its targets and joints read there), then
// rig_rec_emit once emit_primitive has appended its vertices (orig: each one's primitive vertex;
// flat: split per face corner, three consecutive vertices a face).
void rig_rec_primitive(RigRec &r, const tinygltf::Model &m, const tinygltf::Primitive &p, const char *where,
                       const std::vector<double> &P, const std::vector<double> &N, const std::vector<double> &T,
                       const Deform *d);
void rig_rec_emit(RigRec &r, const std::vector<uint32_t> &orig, bool flat, uint32_t base);
// The JOINTS_n / WEIGHTS_n sets of a primitive (nv vertices) in turn: fn(set, J, W), 4 per vertex.
void skin_sets(const tinygltf::Model &m, const tinygltf::Primitive &p, const char *where, size_t nv,
               const std::function<void(const std::string &js, const std::vector<double> &J,
                                        const std::vector<double> &W)> &fn);

// Primitive pi of mesh mi under world transform M, appended to b: triangle lists, strips and
// fans (triangulated); points and lines are counted in b.points_lines and skipped; a zero-scale
// transform adds nothing. Without NORMAL the faces get flat normals (their vertices split).
// d (may be nullptr: undeformed) gives the morph weights and the skin.
void add_primitive(const tinygltf::Model &m, int mi, int pi, const Mat4 &M, Builder &b, const Deform *d = nullptr);
// b as an io mesh (malloc'd arrays; tangents and UV1 only where every primitive had them,
// colours and uv0_missing where some primitive had COLOR_0 or lacked TEXCOORD_0).
void to_io_mesh(const Builder &b, nacre_io_mesh *out);

// Opens a .gltf or .glb file (regular files only, the .glb header checked, buffers read as
// regular files only). `images` is tinygltf's image callback with its user data; nullptr skips
// images (geometry does not need them, so a missing texture cannot fail a load).
// A file that requires an extension nacre lacks is refused, naming it.
void load_model(const char *path, tinygltf::Model &model, tinygltf::LoadImageDataFunction images, void *user);
// "no triangles" with what the file had instead (points or lines), for both loaders.
[[noreturn]] void fail_no_triangles(int points_lines);

// Every node of the default scene (else every root node, else every mesh without a node, as
// node -1) with its world transform, parents before children. A node reached twice (a cycle, a
// shared child) fails.
using NodeVisit = std::function<void(int node, int mesh, const Mat4 &world)>;
void walk(const tinygltf::Model &m, const NodeVisit &visit, const Pose *pose = nullptr);
// The merged triangles of every mesh the walk reaches, deformed under the pose (nacre_io_gltf_load
// with pose nullptr; the rig's frames otherwise); with `material` (not NACRE_IO_ALL_MATERIALS)
// only the primitives of that glTF material (-1: none), as the scene loader groups them.
// `before` (may be nullptr) sees each mesh instance with its deform before its primitives.
using InstanceVisit = std::function<void(int node, int mesh, const Mat4 &world, const Deform &d)>;
void build_merged(const tinygltf::Model &m, const Pose *pose, Builder &b, int material = NACRE_IO_ALL_MATERIALS,
                  const InstanceVisit &before = nullptr);

// The entry checks both C entry points share: `out` given (then zeroed) and a path. False with
// the message in err otherwise ("fn: null output", "no glTF path given").
bool begin_load(const char *fn, const char *path, void *out, size_t out_size, char *err, size_t errlen);

// Runs f (a loader's body: 0 on success), turning whatever it throws into "path: why" in err and
// -1, so no C++ exception reaches C.
template <typename F> int guarded(const char *path, char *err, size_t errlen, F &&f)
{
    try {
        return f();
    } catch (const Fail &e) {
        set_err(err, errlen, "%s: %s", path, e.what());
    } catch (const std::bad_alloc &) {
        set_err(err, errlen, "%s: out of memory", path);
    } catch (const std::exception &e) {
        set_err(err, errlen, "%s: %s", path, e.what());
    } catch (...) {
        set_err(err, errlen, "%s: unexpected error in the glTF reader", path);
    }
    return -1;
}

} // namespace nacre_gltf

#endif
