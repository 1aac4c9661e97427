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

extern "C" {

int nacre_io_gltf_load(const char *path, nacre_io_mesh *out, char *err, size_t errlen)
{
    if (!nacre_gltf::begin_load("nacre_io_gltf_load", path, out, sizeof *out, err, errlen)) return -1;
    return nacre_gltf::guarded(path, err, errlen, [&]() {
        nacre_gltf::Builder b;
        tinygltf::Model model;
        nacre_gltf::load_model(path, model, nullptr, nullptr);
        nacre_gltf::build_merged(model, nullptr, b); // the default pose
        if (b.idx.empty()) nacre_gltf::fail_no_triangles(b.points_lines);
        nacre_gltf::to_io_mesh(b, out);
        return 0;
    });
}

} // extern "C"
