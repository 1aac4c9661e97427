// KHR_draco_mesh_compression through libdraco (gltf_draco.h): the extension's buffer view decoded
// into points and faces, every attribute it names converted to doubles (libdraco undoes its own
// quantization and normalization), bounds and counts checked before they are used.
#include "gltf_draco.h"
#include "gltf_accessor.h"

#include <draco/compression/decode.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace nacre_gltf {

bool draco_prepare_json(std::string &text)
{
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("meshes") || !j["meshes"].is_array()) return false;
    bool moved = false;
    for (auto &mesh : j["meshes"]) {
        if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
        for (auto &p : mesh["primitives"]) {
            if (!p.is_object() || !p.contains("extensions") || !p["extensions"].is_object() ||
                !p["extensions"].contains("KHR_draco_mesh_compression") || !p.contains("indices"))
                continue;
            auto &ext = p["extensions"]["KHR_draco_mesh_compression"];
            if (!ext.is_object()) continue;
            ext["nacre_indices"] = p["indices"];
            p.erase("indices");
            moved = true;
        }
    }
    if (moved) text = j.dump();
    return moved;
}

void draco_decode(const tinygltf::Model &m, const tinygltf::Value &ext, const char *where, DracoPrimitive &out)
{
    if (!ext.IsObject() || !ext.Has("bufferView") || !ext.Get("bufferView").IsNumber() || !ext.Has("attributes") ||
        !ext.Get("attributes").IsObject())
        fail("%s: KHR_draco_mesh_compression needs a bufferView and attributes", where);
    size_t len = 0;
    const unsigned char *data = view_bytes(m, ext.Get("bufferView").GetNumberAsInt(), &len, where);
    draco::DecoderBuffer buf;
    buf.Init(reinterpret_cast<const char *>(data), len);
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buf);
    if (!decoded.ok()) fail("%s: the Draco data cannot be decoded: %s", where, decoded.status().error_msg());
    const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
    out.points = mesh->num_points();
    if (out.points == 0 || mesh->num_faces() == 0) fail("%s: the Draco data holds no triangles", where);
    const tinygltf::Value &attrs = ext.Get("attributes");
    for (const std::string &name : attrs.Keys()) {
        const tinygltf::Value &id = attrs.Get(name);
        if (!id.IsNumber() || id.GetNumberAsInt() < 0)
            fail("%s: KHR_draco_mesh_compression attribute %s needs a Draco attribute id", where, name.c_str());
        const draco::PointAttribute *a = mesh->GetAttributeByUniqueId(uint32_t(id.GetNumberAsInt()));
        if (!a) fail("%s: the Draco data has no attribute %d (%s)", where, id.GetNumberAsInt(), name.c_str());
        const int n = a->num_components();
        if (n < 1 || n > 4) fail("%s: Draco attribute %s has %d components", where, name.c_str(), n);
        std::vector<double> &v = out.attrs[name];
        v.resize(out.points * size_t(n));
        float tmp[4];
        for (draco::PointIndex i(0); i < uint32_t(out.points); ++i) {
            if (!a->ConvertValue<float>(a->mapped_index(i), int8_t(n), tmp))
                fail("%s: Draco attribute %s cannot be read as numbers", where, name.c_str());
            for (int c = 0; c < n; c++) {
                if (!std::isfinite(tmp[c])) fail("%s: Draco attribute %s is not finite", where, name.c_str());
                v[size_t(i.value()) * size_t(n) + size_t(c)] = tmp[c];
            }
        }
        out.comps[name] = n;
    }
    out.indices.reserve(size_t(mesh->num_faces()) * 3);
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
        for (int k = 0; k < 3; k++) {
            const uint32_t v = mesh->face(f)[k].value();
            if (v >= out.points) fail("%s: Draco face %u names point %u of %zu", where, f.value(), v, out.points);
            out.indices.push_back(v);
        }
}

} // namespace nacre_gltf
