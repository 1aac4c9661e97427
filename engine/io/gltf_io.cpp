// tinygltf behind nacre_io_gltf_load: every triangle primitive reachable from the scene, node
// transforms applied, merged into one indexed list. Opening, the node walk and the primitives
// are shared with the scene loader (gltf_model.cpp); accessors are read with every bound checked
// (gltf_accessor.cpp), because a broken file must give an error, never a crash.
#include "gltf_model.h"
#include "gltf_accessor.h"
#include "io.h"
#include "io_err.h"

#include <cstdlib>
#include <cstring>

namespace {

using nacre_gltf::fail;

void add_mesh(const tinygltf::Model &m, int mi, const nacre_gltf::Mat4 &M, nacre_gltf::Builder &b)
{
    if (mi < 0 || size_t(mi) >= m.meshes.size()) fail("mesh %d does not exist", mi);
    for (size_t pi = 0; pi < m.meshes[size_t(mi)].primitives.size(); pi++)
        nacre_gltf::add_primitive(m, mi, int(pi), M, b);
}

} // namespace

extern "C" {

int nacre_io_gltf_load(const char *path, nacre_io_mesh *out, char *err, size_t errlen)
{
    if (!nacre_gltf::begin_load("nacre_io_gltf_load", path, out, sizeof *out, err, errlen)) return -1;
    return nacre_gltf::guarded(path, err, errlen, [&]() {
        nacre_gltf::Builder b;
        tinygltf::Model model;
        nacre_gltf::load_model(path, model, nullptr, nullptr);
        nacre_gltf::walk(model, [&](int, int mesh, const nacre_gltf::Mat4 &M) {
            if (mesh >= 0) add_mesh(model, mesh, M, b);
        });
        if (b.idx.empty()) nacre_gltf::fail_no_triangles(b.points_lines);
        nacre_gltf::to_io_mesh(b, out);
        return 0;
    });
}

} // extern "C"
