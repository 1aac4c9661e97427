// glTF accessors, read with every bound checked (gltf_accessor.h): types, component types,
// buffer views and strides are validated before a byte is read, because a broken file must give
// an error, never a crash.
#include "gltf_accessor.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace nacre_gltf {

void fail(const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    throw Fail(buf);
}

namespace {

const char *type_name(int type)
{
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    }
    return "unknown";
}

int type_components(int type)
{
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    }
    return 0;
}

int component_size(int ct)
{
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    }
    return 0;
}

} // namespace

View checked_view(const tinygltf::Model &m, int ai, const char *what, int want_type, Kind kind)
{
    if (ai < 0 || size_t(ai) >= m.accessors.size())
        fail("%s: accessor %d does not exist", what, ai);
    const tinygltf::Accessor &a = m.accessors[size_t(ai)];
    if (a.sparse.isSparse) fail("%s: accessor %d is sparse, which nacre does not support", what, ai);
    if (a.type != want_type)
        fail("%s: accessor %d has type %s, expected %s", what, ai, type_name(a.type),
             type_name(want_type));
    const int ct = a.componentType;
    bool ok_ct = false;
    switch (kind) {
    case Kind::Float: ok_ct = ct == TINYGLTF_COMPONENT_TYPE_FLOAT; break;
    case Kind::FloatOrNormalized:
        ok_ct = ct == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                (a.normalized && (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                  ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                                  ct == TINYGLTF_COMPONENT_TYPE_BYTE ||
                                  ct == TINYGLTF_COMPONENT_TYPE_SHORT));
        break;
    case Kind::Index:
        ok_ct = !a.normalized && (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                  ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                                  ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
        break;
    }
    if (!ok_ct)
        fail("%s: accessor %d has component type %d%s, which is not allowed here", what, ai, ct,
             a.normalized ? " (normalized)" : "");
    if (a.count == 0) fail("%s: accessor %d has no elements", what, ai);
    if (a.bufferView < 0 || size_t(a.bufferView) >= m.bufferViews.size())
        fail("%s: accessor %d has no valid bufferView (%d)", what, ai, a.bufferView);
    const tinygltf::BufferView &bv = m.bufferViews[size_t(a.bufferView)];
    if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size())
        fail("%s: bufferView %d refers to buffer %d, which does not exist", what, a.bufferView,
             bv.buffer);
    const std::vector<unsigned char> &data = m.buffers[size_t(bv.buffer)].data;
    if (data.empty()) fail("%s: buffer %d is empty or could not be read", what, bv.buffer);
    if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
        fail("%s: bufferView %d (offset %zu, length %zu) runs past the end of buffer %d (%zu "
             "bytes): the buffer is short",
             what, a.bufferView, bv.byteOffset, bv.byteLength, bv.buffer, data.size());
    const int comps = type_components(a.type);
    const size_t elem = size_t(component_size(ct)) * size_t(comps);
    const size_t stride = bv.byteStride ? bv.byteStride : elem;
    if (stride < elem)
        fail("%s: bufferView %d has byteStride %zu, smaller than one element (%zu bytes)", what,
             a.bufferView, stride, elem);
    // count <= byteLength bounds the product below, so it cannot overflow.
    if (a.byteOffset > bv.byteLength || a.count > bv.byteLength ||
        (a.count - 1) * stride + elem > bv.byteLength - a.byteOffset)
        fail("%s: accessor %d (offset %zu, %zu elements of %zu bytes, stride %zu) runs past the "
             "end of bufferView %d (%zu bytes)",
             what, ai, a.byteOffset, a.count, elem, stride, a.bufferView, bv.byteLength);
    return View{data.data() + bv.byteOffset + a.byteOffset, stride, a.count, comps, ct,
                a.normalized};
}

double read_component(const unsigned char *p, int ct, bool normalized)
{
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        int8_t v;
        std::memcpy(&v, p, 1);
        return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
    }
    }
    return 0.0;
}

std::vector<double> read_attr(const tinygltf::Model &m, int ai, const char *what, int want_type,
                              Kind kind, size_t want_count)
{
    View v = checked_view(m, ai, what, want_type, kind);
    if (want_count && v.count != want_count)
        fail("%s: accessor %d has %zu elements but POSITION has %zu", what, ai, v.count,
             want_count);
    const size_t csize = size_t(component_size(v.ctype));
    std::vector<double> out(v.count * size_t(v.comps));
    for (size_t i = 0; i < v.count; i++)
        for (int c = 0; c < v.comps; c++) {
            double x = read_component(v.base + i * v.stride + size_t(c) * csize, v.ctype,
                                      v.normalized);
            if (!std::isfinite(x)) fail("%s: element %zu is not a finite number", what, i);
            out[i * size_t(v.comps) + size_t(c)] = x;
        }
    return out;
}

} // namespace nacre_gltf
