// Internal to engine/io: glTF accessors read with every bound checked (gltf_accessor.cpp), for
// gltf_io.cpp. A failed check throws Fail with the message; the loader catches it once.
#ifndef NACRE_GLTF_ACCESSOR_H
#define NACRE_GLTF_ACCESSOR_H

#include <tiny_gltf.h>

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace nacre_gltf {

struct Fail : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Throws Fail with the formatted message.
[[noreturn]] __attribute__((format(printf, 1, 2))) void fail(const char *fmt, ...);

// What a caller accepts from an accessor.
// Quantized: float or any 8/16-bit integer, normalized or not (KHR_mesh_quantization).
enum class Kind { Float, FloatOrNormalized, Quantized, Index };

// Where an accessor's elements lie, after every bound has been checked.
struct View {
    const unsigned char *base;
    size_t stride;
    size_t count;
    int comps;
    int ctype;
    bool normalized;
};

// Buffer view bv_index's bytes (*len of them), inside its buffer.
const unsigned char *view_bytes(const tinygltf::Model &m, int bv_index, size_t *len, const char *what);
// Accessor ai of the wanted type and kind, inside its buffer (its sparse part left to read_elements); `what` names it in messages.
View checked_view(const tinygltf::Model &m, int ai, const char *what, int want_type, Kind kind);
// One component at p, as a double (normalized integers scaled as glTF says).
double read_component(const unsigned char *p, int ct, bool normalized);
// All elements as doubles, comps per element, sparse accessors applied over their base (or
// zeros); any non-finite value is an error.
std::vector<double> read_elements(const tinygltf::Model &m, int ai, const char *what, int want_type, Kind kind);
// read_elements, and want_count > 0: the count POSITION has.
std::vector<double> read_attr(const tinygltf::Model &m, int ai, const char *what, int want_type, Kind kind,
                              size_t want_count);

} // namespace nacre_gltf

#endif
