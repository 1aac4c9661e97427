// Internal to engine/io: KHR_draco_mesh_compression through libdraco (gltf_draco.cpp, built where
// libdraco-dev is installed: NACRE_HAVE_DRACO). A failed check throws Fail, as in gltf_accessor.h.
#ifndef NACRE_GLTF_DRACO_H
#define NACRE_GLTF_DRACO_H

#include <tiny_gltf.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace nacre_gltf {

// A Draco-compressed primitive decoded: each attribute the extension names (by its glTF name),
// `comps` doubles per point, and the triangles' indices.
struct DracoPrimitive {
    std::map<std::string, std::vector<double>> attrs;
    std::map<std::string, int> comps;
    std::vector<uint32_t> indices;
    size_t points = 0;
};

// Decodes the primitive's extension object `ext` ({"bufferView", "attributes"}); `where` names the
// primitive in messages.
void draco_decode(const tinygltf::Model &m, const tinygltf::Value &ext, const char *where, DracoPrimitive &out);

// tinygltf refuses a primitive whose indices accessor has no bufferView, which is what a Draco
// primitive's is. Given the file's JSON, moves each Draco primitive's "indices" into its extension
// object (as "nacre_indices", unused: Draco carries the faces); true if anything moved.
bool draco_prepare_json(std::string &json);

} // namespace nacre_gltf

#endif
