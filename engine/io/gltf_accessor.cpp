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
    case TINYGLTF_TYPE_MAT4: return 16; // a skin's inverse bind matrices (float: no padding)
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

const unsigned char *view_bytes(const tinygltf::Model &m, int bv_index, size_t *len, const char *what)
{
    if (bv_index < 0 || size_t(bv_index) >= m.bufferViews.size())
        fail("%s: bufferView %d does not exist", what, bv_index);
    const tinygltf::BufferView &bv = m.bufferViews[size_t(bv_index)];
    if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size())
        fail("%s: bufferView %d refers to buffer %d, which does not exist", what, bv_index, bv.buffer);
    const std::vector<unsigned char> &data = m.buffers[size_t(bv.buffer)].data;
    if (data.empty()) fail("%s: buffer %d is empty or could not be read", what, bv.buffer);
    if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
        fail("%s: bufferView %d (offset %zu, length %zu) runs past the end of buffer %d (%zu "
             "bytes): the buffer is short",
             what, bv_index, bv.byteOffset, bv.byteLength, bv.buffer, data.size());
    *len = bv.byteLength;
    return data.data() + bv.byteOffset;
}

namespace {

bool ct_allowed(Kind kind, int ct, bool normalized)
{
    const bool small_int = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                           ct == TINYGLTF_COMPONENT_TYPE_BYTE || ct == TINYGLTF_COMPONENT_TYPE_SHORT;
    switch (kind) {
    case Kind::Float: return ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
    case Kind::FloatOrNormalized: return ct == TINYGLTF_COMPONENT_TYPE_FLOAT || (normalized && small_int);
    case Kind::Quantized: return ct == TINYGLTF_COMPONENT_TYPE_FLOAT || small_int;
    case Kind::Index:
        return !normalized && (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                               ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                               ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    }
    return false;
}

// `count` elements of `elem` bytes at `offset` in buffer view `bv_index` (stride: the view's,
// else tight), every bound checked; `whose` names the accessor (or its sparse part) in messages.
View checked_span(const tinygltf::Model &m, int bv_index, size_t offset, size_t count, int comps, int ct,
                  bool normalized, bool use_view_stride, const char *what, const char *whose)
{
    if (bv_index < 0 || size_t(bv_index) >= m.bufferViews.size())
        fail("%s: %s has no valid bufferView (%d)", what, whose, bv_index);
    size_t len = 0;
    const unsigned char *data = view_bytes(m, bv_index, &len, what);
    const tinygltf::BufferView &bv = m.bufferViews[size_t(bv_index)];
    const size_t elem = size_t(component_size(ct)) * size_t(comps);
    const size_t stride = use_view_stride && bv.byteStride ? bv.byteStride : elem;
    if (stride < elem)
        fail("%s: bufferView %d has byteStride %zu, smaller than one element (%zu bytes)", what, bv_index, stride,
             elem);
    // count <= byteLength bounds the product below, so it cannot overflow.
    if (offset > bv.byteLength || count > bv.byteLength || (count - 1) * stride + elem > bv.byteLength - offset)
        fail("%s: %s (offset %zu, %zu elements of %zu bytes, stride %zu) runs past the "
             "end of bufferView %d (%zu bytes)",
             what, whose, offset, count, elem, stride, bv_index, bv.byteLength);
    return View{data + offset, stride, count, comps, ct, normalized};
}

} // namespace

View checked_view(const tinygltf::Model &m, int ai, const char *what, int want_type, Kind kind)
{
    if (ai < 0 || size_t(ai) >= m.accessors.size())
        fail("%s: accessor %d does not exist", what, ai);
    const tinygltf::Accessor &a = m.accessors[size_t(ai)];
    if (a.type != want_type)
        fail("%s: accessor %d has type %s, expected %s", what, ai, type_name(a.type),
             type_name(want_type));
    const int ct = a.componentType;
    if (!ct_allowed(kind, ct, a.normalized))
        fail("%s: accessor %d has component type %d%s, which is not allowed here%s", what, ai, ct,
             a.normalized ? " (normalized)" : "",
             kind == Kind::Float || kind == Kind::FloatOrNormalized
                 ? " (integer vertex attributes need KHR_mesh_quantization)"
                 : "");
    if (a.count == 0) fail("%s: accessor %d has no elements", what, ai);
    char whose[64];
    snprintf(whose, sizeof whose, "accessor %d", ai);
    return checked_span(m, a.bufferView, a.byteOffset, a.count, type_components(a.type), ct, a.normalized, true,
                        what, whose);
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

std::vector<double> read_elements(const tinygltf::Model &m, int ai, const char *what, int want_type, Kind kind)
{
    if (ai < 0 || size_t(ai) >= m.accessors.size()) fail("%s: accessor %d does not exist", what, ai);
    const tinygltf::Accessor &a = m.accessors[size_t(ai)];
    std::vector<double> out;
    size_t comps = 0;
    auto read = [&](const View &v, size_t i, int c) {
        double x = read_component(v.base + i * v.stride + size_t(c) * size_t(component_size(v.ctype)), v.ctype,
                                  v.normalized);
        if (!std::isfinite(x)) fail("%s: element %zu is not a finite number", what, i);
        return x;
    };
    if (a.sparse.isSparse && a.bufferView < 0) {
        // A sparse accessor without a bufferView starts from zeros (glTF 2.0, 3.6.2.3).
        if (a.type != want_type)
            fail("%s: accessor %d has type %s, expected %s", what, ai, type_name(a.type), type_name(want_type));
        if (!ct_allowed(kind, a.componentType, a.normalized))
            fail("%s: accessor %d has component type %d, which is not allowed here", what, ai, a.componentType);
        if (a.count == 0) fail("%s: accessor %d has no elements", what, ai);
        if (a.count > (size_t(1) << 28)) fail("%s: accessor %d has too many elements (%zu)", what, ai, a.count);
        comps = size_t(type_components(a.type));
        out.assign(a.count * comps, 0.0);
    } else {
        View v = checked_view(m, ai, what, want_type, kind);
        comps = size_t(v.comps);
        out.resize(v.count * comps);
        for (size_t i = 0; i < v.count; i++)
            for (int c = 0; c < v.comps; c++) out[i * comps + size_t(c)] = read(v, i, c);
    }
    if (!a.sparse.isSparse) return out;
    // Sparse: `count` indices (strictly increasing, as the spec requires) and their values
    // replace the base elements; neither part may have a byteStride.
    const int n = a.sparse.count;
    if (n <= 0 || size_t(n) > a.count)
        fail("%s: accessor %d: sparse count %d must be in [1, %zu]", what, ai, n, a.count);
    const int ict = a.sparse.indices.componentType;
    if (!ct_allowed(Kind::Index, ict, false))
        fail("%s: accessor %d: sparse indices have component type %d (need an unsigned integer)", what, ai, ict);
    if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
        fail("%s: accessor %d: sparse byteOffset is negative", what, ai);
    char whose[96];
    snprintf(whose, sizeof whose, "accessor %d's sparse indices", ai);
    View iv = checked_span(m, a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset), size_t(n), 1, ict,
                           false, false, what, whose);
    snprintf(whose, sizeof whose, "accessor %d's sparse values", ai);
    View vv = checked_span(m, a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset), size_t(n), int(comps),
                           a.componentType, a.normalized, false, what, whose);
    double prev = -1.0;
    for (size_t k = 0; k < size_t(n); k++) {
        const double at = read_component(iv.base + k * iv.stride, ict, false);
        if (!(at > prev) || at >= double(a.count))
            fail("%s: accessor %d: sparse index %zu is %.0f (indices must increase and stay below %zu)", what, ai, k,
                 at, a.count);
        prev = at;
        for (size_t c = 0; c < comps; c++) out[size_t(at) * comps + c] = read(vv, k, int(c));
    }
    return out;
}

std::vector<double> read_attr(const tinygltf::Model &m, int ai, const char *what, int want_type,
                              Kind kind, size_t want_count)
{
    std::vector<double> out = read_elements(m, ai, what, want_type, kind);
    const size_t count = out.size() / size_t(type_components(want_type));
    if (want_count && count != want_count)
        fail("%s: accessor %d has %zu elements but POSITION has %zu", what, ai, count, want_count);
    return out;
}

} // namespace nacre_gltf
