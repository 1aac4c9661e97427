// OpenImageIO behind the plain C calls of io.h. Nothing here throws past the boundary, prints,
// or keeps state between calls. image_io.h says which file has which job; this one has the
// size limits and the small helpers they share.
#include "image_io.h"

#include "nacre/util.h"

#include <cmath>
#include <cstring>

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

bool check_decoded(const char *path, long long w, long long h, char *err, size_t errlen)
{
    const unsigned long long cap = nacre_input_limits_get().decoded_bytes;
    const unsigned long long bytes = (unsigned long long)w * (unsigned long long)h * 4ull * sizeof(float);
    if (bytes <= cap) return true;
    set_err(err, errlen,
            "%s: image is %lldx%lld, %.0f MiB decoded as float RGBA, over the cap on decoded pixels of "
            "%.0f MiB (raise it with --max-decoded-bytes or NACRE_MAX_DECODED_BYTES)",
            path, w, h, double(bytes) / 1048576.0, double(cap) / 1048576.0);
    return false;
}

const char *const kAcceptedFormats = "PNG, JPEG, OpenEXR, TIFF, PNM/PFM, Radiance HDR, BMP, GIF";

const char *sniff_format(const unsigned char *b, size_t n)
{
    auto starts = [&](const char *m, size_t len) { return n >= len && std::memcmp(b, m, len) == 0; };
    if (starts("\x89PNG\r\n\x1a\n", 8)) return "png";
    if (starts("\xff\xd8\xff", 3)) return "jpg";
    if (starts("\x76\x2f\x31\x01", 4)) return "exr";
    if (starts("II*\0", 4) || starts("MM\0*", 4) || starts("II+\0", 4) || starts("MM\0+", 4)) return "tif";
    if (n >= 3 && b[0] == 'P' && ((b[1] >= '1' && b[1] <= '6') || b[1] == 'f' || b[1] == 'F') &&
        (b[2] == ' ' || b[2] == '\n' || b[2] == '\r' || b[2] == '\t'))
        return b[1] == 'f' || b[1] == 'F' ? "pfm" : "pnm";
    if (starts("#?RADIANCE", 10) || starts("#?RGBE", 6)) return "hdr";
    if (starts("BM", 2) && n >= 14) return "bmp";
    if (starts("GIF87a", 6) || starts("GIF89a", 6)) return "gif";
    return nullptr;
}

uint8_t to_u8(float v)
{
    if (!(v > 0.0f)) return 0; // also NaN
    if (v >= 1.0f) return 255;
    return uint8_t(std::lround(double(v) * 255.0));
}

} // namespace nacre_io
