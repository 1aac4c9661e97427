// tinygltf behind nacre_io_gltf_scene_load: the triangles of every node of the scene grouped by
// glTF material (one group per material index, -1 for none), node transforms applied, and what a
// scene takes from the file besides: each material's name, base colour factor and texture,
// metallic and roughness factors and texture, occlusion texture and strength, emissive factor
// (times KHR_materials_emissive_strength) and texture,
// normal texture and scale, the NACRE_materials_layered binding, embedded image bytes,
// KHR_texture_transform, the KHR_lights_punctual lights of the scene's nodes and the first
// perspective camera. Opening, the node walk and the primitives are shared with
// nacre_io_gltf_load (gltf_model.cpp).
#include "gltf_accessor.h"
#include "gltf_model.h"
#include "io.h"
#include "io_err.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using nacre_gltf::fail;
using nacre_gltf::Mat4;

// Image bytes tinygltf decoded (data URIs, buffer views), by image index; external files are
// kept as paths, so their bytes are dropped here. A buffer view's bytes are copied after the
// load, bounds checked: tinygltf hands the callback the view's length without checking that
// it fits its buffer (fuzz_scene_gltf read past a buffer that way).
struct Images {
    std::map<int, std::vector<unsigned char>> bytes;
    std::vector<int> in_views;
};

bool keep_image(tinygltf::Image *image, const int index, std::string *, std::string *, int, int,
                const unsigned char *bytes, int size, void *user)
{
    Images *images = static_cast<Images *>(user);
    if (!image->uri.empty() || !bytes || size <= 0) return true;
    if (image->bufferView >= 0) images->in_views.push_back(index);
    else images->bytes[index].assign(bytes, bytes + size);
    return true;
}

void copy_view_images(const tinygltf::Model &m, Images &images)
{
    for (int i : images.in_views) {
        if (i < 0 || size_t(i) >= m.images.size()) continue;
        const int v = m.images[size_t(i)].bufferView;
        if (v < 0 || size_t(v) >= m.bufferViews.size()) fail("image %d: buffer view %d does not exist", i, v);
        const tinygltf::BufferView &bv = m.bufferViews[size_t(v)];
        if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size())
            fail("image %d: buffer view %d names buffer %d, which does not exist", i, v, bv.buffer);
        const std::vector<unsigned char> &data = m.buffers[size_t(bv.buffer)].data;
        if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
            fail("image %d: buffer view %d (%zu bytes at offset %zu) runs past the end of buffer %d (%zu bytes)", i,
                 v, bv.byteLength, bv.byteOffset, bv.buffer, data.size());
        images.bytes[i].assign(data.begin() + long(bv.byteOffset), data.begin() + long(bv.byteOffset + bv.byteLength));
    }
}

char *dup(const std::string &s)
{
    char *p = static_cast<char *>(std::malloc(s.size() + 1));
    if (!p) throw std::bad_alloc();
    std::memcpy(p, s.c_str(), s.size() + 1);
    return p;
}

std::string dir_of(const std::string &path)
{
    size_t slash = path.rfind('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string material_label(const tinygltf::Model &m, int mi)
{
    const std::string &n = m.materials[size_t(mi)].name;
    return "material " + std::to_string(mi) + (n.empty() ? std::string() : " ('" + n + "')");
}

double number(const tinygltf::Value &v, const std::string &what)
{
    if (!v.IsNumber() || !std::isfinite(v.GetNumberAsDouble())) fail("%s must be a finite number", what.c_str());
    return v.GetNumberAsDouble();
}

void pair(const tinygltf::Value &v, const std::string &what, float out[2])
{
    if (!v.IsArray() || v.ArrayLen() != 2) fail("%s must be an array of 2 numbers", what.c_str());
    for (int i = 0; i < 2; i++) out[i] = float(number(v.Get(i), what));
}

void read_texture(const tinygltf::Model &m, const std::string &dir, const Images &images, int index, int texcoord,
                  const tinygltf::ExtensionMap &ext, const std::string &what, nacre_io_gltf_texture *t)
{
    if (index < 0) return;
    if (size_t(index) >= m.textures.size()) fail("%s: texture %d does not exist", what.c_str(), index);
    const int source = m.textures[size_t(index)].source;
    if (source < 0 || size_t(source) >= m.images.size())
        fail("%s: texture %d has no image (source %d)", what.c_str(), index, source);
    t->present = 1;
    t->texture = index;
    t->image = source;
    t->texcoord = texcoord;
    t->scale[0] = t->scale[1] = 1.0f;
    t->wrap_s = t->wrap_t = TINYGLTF_TEXTURE_WRAP_REPEAT;
    t->mag_filter = t->min_filter = -1;
    const int sampler = m.textures[size_t(index)].sampler;
    if (sampler >= 0) {
        if (size_t(sampler) >= m.samplers.size()) fail("%s: sampler %d does not exist", what.c_str(), sampler);
        const tinygltf::Sampler &sm = m.samplers[size_t(sampler)];
        t->wrap_s = sm.wrapS, t->wrap_t = sm.wrapT, t->mag_filter = sm.magFilter, t->min_filter = sm.minFilter;
    }
    auto it = ext.find("KHR_texture_transform");
    if (it != ext.end()) {
        const tinygltf::Value &x = it->second;
        const std::string label = what + " KHR_texture_transform";
        if (!x.IsObject()) fail("%s must be an object", label.c_str());
        t->has_transform = 1;
        if (x.Has("offset")) pair(x.Get("offset"), label + " offset", t->offset);
        if (x.Has("scale")) pair(x.Get("scale"), label + " scale", t->scale);
        if (x.Has("rotation")) t->rotation = float(number(x.Get("rotation"), label + " rotation"));
        if (x.Has("texCoord")) {
            double tc = number(x.Get("texCoord"), label + " texCoord");
            if (tc < 0 || tc != std::floor(tc) || tc > 255) fail("%s texCoord must be a small integer", label.c_str());
            t->texcoord = int(tc);
        }
    }
    const tinygltf::Image &img = m.images[size_t(source)];
    if (!img.uri.empty()) {
        t->path = dup(img.uri[0] == '/' ? img.uri : dir + img.uri);
        return;
    }
    auto b = images.bytes.find(source);
    if (b == images.bytes.end() || b->second.empty())
        fail("%s: image %d has no data (neither a file nor embedded bytes)", what.c_str(), source);
    t->data = static_cast<unsigned char *>(std::malloc(b->second.size()));
    if (!t->data) throw std::bad_alloc();
    std::memcpy(t->data, b->second.data(), b->second.size());
    t->size = b->second.size();
}

// A map only the PBR fallback reads: one whose texture has no core image (its image only in an
// extension such as KHR_texture_basisu) is left absent, so an asset that loaded before these maps
// were read still loads.
void read_surface_texture(const tinygltf::Model &m, const std::string &dir, const Images &images, int index, int texcoord,
                          const tinygltf::ExtensionMap &ext, const std::string &what, nacre_io_gltf_texture *t)
{
    if (index >= 0 && size_t(index) < m.textures.size() && m.textures[size_t(index)].source < 0) return;
    read_texture(m, dir, images, index, texcoord, ext, what, t);
}

void read_material(const tinygltf::Model &m, int mi, const std::string &dir, const Images &images,
                   nacre_io_gltf_material *out)
{
    const tinygltf::Material &mat = m.materials[size_t(mi)];
    const std::string label = material_label(m, mi);
    out->name = dup(mat.name);
    const std::vector<double> &f = mat.pbrMetallicRoughness.baseColorFactor;
    for (int c = 0; c < 4; c++) out->base_color[c] = 1.0f;
    if (!f.empty()) {
        if (f.size() != 4) fail("%s: baseColorFactor must be 4 numbers", label.c_str());
        for (int c = 0; c < 4; c++) {
            if (!std::isfinite(f[size_t(c)]) || f[size_t(c)] < 0 || f[size_t(c)] > 1)
                fail("%s: baseColorFactor must be 4 numbers in [0, 1]", label.c_str());
            out->base_color[c] = float(f[size_t(c)]);
        }
    }
    const double mr[2] = {mat.pbrMetallicRoughness.metallicFactor, mat.pbrMetallicRoughness.roughnessFactor};
    for (int c = 0; c < 2; c++)
        if (!std::isfinite(mr[c]) || mr[c] < 0 || mr[c] > 1)
            fail("%s: %s must be a number in [0, 1]", label.c_str(), c ? "roughnessFactor" : "metallicFactor");
    out->metallic = float(mr[0]), out->roughness = float(mr[1]);
    double strength = 1.0;
    auto es = mat.extensions.find("KHR_materials_emissive_strength");
    if (es != mat.extensions.end() && es->second.IsObject() && es->second.Has("emissiveStrength")) {
        const tinygltf::Value &v = es->second.Get("emissiveStrength");
        strength = v.IsNumber() ? v.GetNumberAsDouble() : -1.0;
        if (!std::isfinite(strength) || strength < 0)
            fail("%s: KHR_materials_emissive_strength emissiveStrength must be a number >= 0", label.c_str());
    }
    const std::vector<double> &e = mat.emissiveFactor;
    if (e.size() != 3) fail("%s: emissiveFactor must be 3 numbers", label.c_str());
    for (int c = 0; c < 3; c++) {
        if (!std::isfinite(e[size_t(c)]) || e[size_t(c)] < 0 || e[size_t(c)] > 1)
            fail("%s: emissiveFactor must be 3 numbers in [0, 1]", label.c_str());
        out->emissive[c] = float(e[size_t(c)] * strength);
    }
    const tinygltf::TextureInfo &bt = mat.pbrMetallicRoughness.baseColorTexture;
    read_texture(m, dir, images, bt.index, bt.texCoord, bt.extensions, label + " baseColorTexture",
                 &out->base_color_texture);
    const tinygltf::TextureInfo &mt = mat.pbrMetallicRoughness.metallicRoughnessTexture;
    read_surface_texture(m, dir, images, mt.index, mt.texCoord, mt.extensions, label + " metallicRoughnessTexture",
                         &out->metallic_roughness_texture);
    const tinygltf::OcclusionTextureInfo &ot = mat.occlusionTexture;
    read_surface_texture(m, dir, images, ot.index, ot.texCoord, ot.extensions, label + " occlusionTexture",
                         &out->occlusion_texture);
    if (!std::isfinite(ot.strength) || ot.strength < 0 || ot.strength > 1)
        fail("%s: occlusionTexture strength must be a number in [0, 1]", label.c_str());
    out->occlusion_strength = float(ot.strength);
    const tinygltf::TextureInfo &et = mat.emissiveTexture;
    read_surface_texture(m, dir, images, et.index, et.texCoord, et.extensions, label + " emissiveTexture",
                         &out->emissive_texture);
    const tinygltf::NormalTextureInfo &nt = mat.normalTexture;
    read_texture(m, dir, images, nt.index, nt.texCoord, nt.extensions, label + " normalTexture", &out->normal_texture);
    if (!std::isfinite(nt.scale)) fail("%s: normalTexture scale is not finite", label.c_str());
    out->normal_scale = float(nt.scale);
    auto it = mat.extensions.find("NACRE_materials_layered");
    if (it != mat.extensions.end()) {
        const tinygltf::Value &x = it->second;
        if (!x.IsObject() || !x.Has("material") || !x.Get("material").IsString() ||
            x.Get("material").Get<std::string>().empty())
            fail("%s: NACRE_materials_layered needs a \"material\" string (a nacre material file)", label.c_str());
        const std::string rel = x.Get("material").Get<std::string>();
        out->layered = dup(rel[0] == '/' ? rel : dir + rel);
    }
}

// Column c of the upper 3x3, normalised; false when it has no length.
bool axis(const Mat4 &M, int c, float sign, float out[3])
{
    double v[3] = {M[size_t(c * 4)], M[size_t(c * 4 + 1)], M[size_t(c * 4 + 2)]};
    double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 0.0) || !std::isfinite(len)) return false;
    for (int k = 0; k < 3; k++) out[k] = float(sign * v[k] / len);
    return true;
}

void read_light(const tinygltf::Model &m, const tinygltf::Node &n, int ni, const Mat4 &M,
                std::vector<nacre_io_gltf_light> &lights)
{
    auto it = n.extensions.find("KHR_lights_punctual");
    if (it == n.extensions.end()) return;
    const tinygltf::Value &x = it->second;
    if (!x.IsObject() || !x.Has("light") || !x.Get("light").IsNumber())
        fail("node %d: KHR_lights_punctual needs a \"light\" index", ni);
    const int li = x.Get("light").GetNumberAsInt();
    if (li < 0 || size_t(li) >= m.lights.size()) fail("node %d: light %d does not exist", ni, li);
    const tinygltf::Light &L = m.lights[size_t(li)];
    nacre_io_gltf_light o{};
    if (L.type == "directional") o.type = NACRE_IO_LIGHT_DIRECTIONAL;
    else if (L.type == "point") o.type = NACRE_IO_LIGHT_POINT;
    else if (L.type == "spot") o.type = NACRE_IO_LIGHT_SPOT;
    else fail("light %d: unknown type \"%s\"", li, L.type.c_str());
    for (int k = 0; k < 3; k++) o.position[k] = float(M[size_t(12 + k)]);
    if (!axis(M, 2, 1.0f, o.direction)) fail("node %d: the transform of light %d has no +Z axis", ni, li);
    for (int k = 0; k < 3; k++) o.color[k] = 1.0f;
    if (!L.color.empty()) {
        if (L.color.size() != 3) fail("light %d: color must be 3 numbers", li);
        for (int k = 0; k < 3; k++) {
            if (!std::isfinite(L.color[size_t(k)]) || L.color[size_t(k)] < 0) fail("light %d: color must be 3 numbers >= 0", li);
            o.color[k] = float(L.color[size_t(k)]);
        }
    }
    if (!std::isfinite(L.intensity) || L.intensity < 0) fail("light %d: intensity must be a finite number >= 0", li);
    o.intensity = float(L.intensity);
    for (int k = 0; k < 3; k++)
        if (!std::isfinite(o.position[k])) fail("node %d: light %d's position is not finite", ni, li);
    lights.push_back(o);
}

void read_camera(const tinygltf::Model &m, const tinygltf::Node &n, int ni, const Mat4 &M, nacre_io_gltf_scene *s)
{
    if (n.camera < 0) return;
    if (size_t(n.camera) >= m.cameras.size()) fail("node %d: camera %d does not exist", ni, n.camera);
    const tinygltf::Camera &c = m.cameras[size_t(n.camera)];
    if (c.type != "perspective") {
        s->orthographic_cameras++;
        return;
    }
    if (s->has_camera) return;
    const double yfov = c.perspective.yfov;
    if (!std::isfinite(yfov) || !(yfov > 0.0) || yfov >= 3.14159)
        fail("camera %d: yfov must be in (0, pi) radians", n.camera);
    float fwd[3];
    if (!axis(M, 2, -1.0f, fwd)) fail("node %d: the camera's transform has no -Z axis", ni);
    for (int k = 0; k < 3; k++) {
        s->camera_eye[k] = float(M[size_t(12 + k)]);
        s->camera_at[k] = s->camera_eye[k] + fwd[k];
        if (!std::isfinite(s->camera_eye[k]) || !std::isfinite(s->camera_at[k]))
            fail("node %d: the camera's position is not finite", ni);
    }
    s->camera_yfov_deg = float(yfov * 180.0 / 3.14159265358979323846);
    s->has_camera = 1;
}

void load(const char *path, nacre_io_gltf_scene *s)
{
    tinygltf::Model model;
    Images images;
    nacre_gltf::load_model(path, model, keep_image, &images);
    copy_view_images(model, images);
    const std::string dir = dir_of(path);

    // Groups in the order their material is first met.
    std::vector<std::pair<int, nacre_gltf::Builder>> groups;
    std::vector<nacre_io_gltf_light> lights;
    const std::vector<Mat4> worlds = model.skins.empty() ? std::vector<Mat4>() : nacre_gltf::world_matrices(model, nullptr);
    nacre_gltf::walk(model, [&](int ni, int mi, const Mat4 &M) {
        if (ni >= 0) {
            read_light(model, model.nodes[size_t(ni)], ni, M, lights);
            read_camera(model, model.nodes[size_t(ni)], ni, M, s);
        }
        if (mi < 0) return;
        if (size_t(mi) >= model.meshes.size()) fail("mesh %d does not exist", mi);
        const tinygltf::Mesh &mesh = model.meshes[size_t(mi)];
        const nacre_gltf::Deform d = nacre_gltf::deform_for(model, ni, mi, worlds, nullptr); // the default pose
        for (size_t pi = 0; pi < mesh.primitives.size(); pi++) {
            const int mat = mesh.primitives[pi].material;
            if (mat >= 0 && size_t(mat) >= model.materials.size())
                fail("mesh %d primitive %zu: material %d does not exist", mi, pi, mat);
            size_t g = 0;
            while (g < groups.size() && groups[g].first != mat) g++;
            if (g == groups.size()) groups.emplace_back(mat, nacre_gltf::Builder{});
            nacre_gltf::add_primitive(model, mi, int(pi), M, groups[g].second, &d);
        }
    });

    size_t kept = 0;
    int points_lines = 0;
    for (auto &g : groups) kept += g.second.idx.empty() ? 0 : 1, points_lines += g.second.points_lines;
    if (!kept) nacre_gltf::fail_no_triangles(points_lines);
    s->groups = static_cast<nacre_io_gltf_group *>(std::calloc(kept, sizeof *s->groups));
    s->materials = static_cast<nacre_io_gltf_material *>(
        std::calloc(model.materials.empty() ? 1 : model.materials.size(), sizeof *s->materials));
    s->lights = static_cast<nacre_io_gltf_light *>(std::calloc(lights.empty() ? 1 : lights.size(), sizeof *s->lights));
    if (!s->groups || !s->materials || !s->lights) throw std::bad_alloc();
    for (auto &g : groups) {
        if (g.second.idx.empty()) continue; // only points or lines with this material
        nacre_io_gltf_group *o = &s->groups[s->group_count++];
        o->material = g.first;
        nacre_gltf::to_io_mesh(g.second, &o->mesh);
    }
    for (size_t mi = 0; mi < model.materials.size(); mi++) {
        s->material_count = uint32_t(mi + 1); // so a failure frees what this one holds
        read_material(model, int(mi), dir, images, &s->materials[mi]);
    }
    if (!lights.empty()) std::memcpy(s->lights, lights.data(), lights.size() * sizeof *s->lights);
    s->light_count = uint32_t(lights.size());
}

void free_texture(nacre_io_gltf_texture *t)
{
    std::free(t->path);
    std::free(t->data);
}

} // namespace

extern "C" {

int nacre_io_gltf_scene_load(const char *path, nacre_io_gltf_scene *out, char *err, size_t errlen)
{
    if (!nacre_gltf::begin_load("nacre_io_gltf_scene_load", path, out, sizeof *out, err, errlen)) return -1;
    int rc = nacre_gltf::guarded(path, err, errlen, [&]() {
        load(path, out);
        return 0;
    });
    if (rc != 0) nacre_io_gltf_scene_free(out);
    return rc;
}

void nacre_io_gltf_scene_free(nacre_io_gltf_scene *s)
{
    if (!s) return;
    for (uint32_t i = 0; s->groups && i < s->group_count; i++) nacre_io_mesh_free(&s->groups[i].mesh);
    for (uint32_t i = 0; s->materials && i < s->material_count; i++) {
        nacre_io_gltf_material *m = &s->materials[i];
        std::free(m->name);
        std::free(m->layered);
        free_texture(&m->base_color_texture);
        free_texture(&m->normal_texture);
        free_texture(&m->metallic_roughness_texture);
        free_texture(&m->occlusion_texture);
        free_texture(&m->emissive_texture);
    }
    std::free(s->groups);
    std::free(s->materials);
    std::free(s->lights);
    std::memset(s, 0, sizeof *s);
}

} // extern "C"
