// OpenImageIO behind the plain C calls of io.h. Nothing here throws past the boundary, prints,
// or keeps state between calls. image_io.h says which file has which job; this one has the
// size limits and the small helpers they share.
#include "image_io.h"

#include <cmath>

namespace nacre_io {

namespace {
constexpr int kMaxSide = 16384;
constexpr long long kMaxPixels = 1LL << 28;
} // namespace

std::string one_line(std::string s)
{
    for (char &c : s)
        if (c == '\n' || c == '\r') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s.empty() ? std::string("unknown error") : s;
}

bool check_size(const char *path, long long w, long long h, char *err, size_t errlen)
{
    if (w <= 0 || h <= 0) {
        set_err(err, errlen, "%s: image has zero size (%lldx%lld)", path, w, h);
        return false;
    }
    if (w > kMaxSide || h > kMaxSide) {
        set_err(err, errlen, "%s: image is %lldx%lld; nacre accepts at most %d pixels on a side",
                path, w, h, kMaxSide);
        return false;
    }
    if (w * h > kMaxPixels) {
        set_err(err, errlen, "%s: image is %lldx%lld = %lld pixels; nacre accepts at most %lld",
                path, w, h, w * h, kMaxPixels);
        return false;
    }
    return true;
}

uint8_t to_u8(float v)
{
    if (!(v > 0.0f)) return 0; // also NaN
    if (v >= 1.0f) return 255;
    return uint8_t(std::lround(double(v) * 255.0));
}

} // namespace nacre_io
