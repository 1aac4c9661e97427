// Writing images through OpenImageIO: sRGB-encoded 8-bit or half-float EXR, atomically (a
// temporary file beside the target, renamed over it once complete).
#include "io.h"
#include "image_io.h"

#include "nacre/util.h"

#include <OpenImageIO/imageio.h>

#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

using namespace nacre_io;

namespace {

// Linear -> sRGB-encoded, clamped to [0, 1] first (NaN -> 0); the curve is nacre/util.h's.
float srgb_encode(float v)
{
    if (!(v > 0.0f)) return 0.0f; // also NaN
    if (v >= 1.0f) return 1.0f;
    return float(nacre_srgb_encode(v));
}

std::string lower_ext(const std::string &path)
{
    size_t slash = path.find_last_of('/');
    size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string e = path.substr(dot + 1);
    for (char &c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

int write_impl(const char *path, int w, int h, const float *rgba, char *err, size_t errlen)
{
    if (!path || !*path) {
        set_err(err, errlen, "no output path given");
        return -1;
    }
    if (!rgba) {
        set_err(err, errlen, "%s: no pixels to write", path);
        return -1;
    }
    if (!check_size(path, w, h, err, errlen)) return -1;
    const std::string spath(path);
    const std::string ext = lower_ext(spath);
    bool is_exr = ext == "exr";
    bool is_jpeg = ext == "jpg" || ext == "jpeg";
    bool is_8bit = ext == "png" || is_jpeg || ext == "tif" || ext == "tiff";
    if (!is_exr && !is_8bit) {
        set_err(err, errlen, "%s: unsupported output format '%s' (use .png, .jpg, .tif or .exr)",
                path, ext.c_str());
        return -1;
    }

    // Pixels are converted before anything touches the disk.
    const size_t npix = size_t(w) * size_t(h);
    const int nch = is_jpeg ? 3 : 4; // JPEG has no alpha
    std::vector<uint8_t> px8;
    if (is_8bit) {
        px8.resize(npix * size_t(nch));
        for (size_t i = 0; i < npix; i++) {
            const float *s = rgba + i * 4;
            uint8_t *d = px8.data() + i * size_t(nch);
            for (int c = 0; c < 3; c++) d[c] = to_u8(srgb_encode(s[c]));
            if (nch == 4) d[3] = to_u8(s[3]); // alpha is linear coverage, never encoded
        }
    }

    // The temporary keeps the real extension, so OIIO picks the same format for it.
    std::vector<char> tmp_name(spath.size() + ext.size() + 64);
    if (!nacre_temp_reserve(path, ext.c_str(), tmp_name.data(), tmp_name.size(), err, errlen)) return -1;
    const std::string tmp(tmp_name.data());
    bool ok = false;
    {
        auto out = OIIO::ImageOutput::create(tmp);
        if (!out) {
            set_err(err, errlen, "%s: no writer for '.%s': %s", path, ext.c_str(),
                    one_line(OIIO::geterror()).c_str());
        } else {
            OIIO::ImageSpec spec(w, h, nch, is_exr ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
            // Our colour is not premultiplied; without this OIIO divides it by alpha on write.
            spec.attribute("oiio:UnassociatedAlpha", 1);
            if (is_8bit) spec.attribute("oiio:ColorSpace", "sRGB");
            if (is_jpeg) spec.attribute("CompressionQuality", 95);
            if (!out->open(tmp, spec)) {
                set_err(err, errlen, "%s: cannot open for writing: %s", path,
                        one_line(out->geterror()).c_str());
            } else {
                bool wrote = is_8bit ? out->write_image(OIIO::TypeDesc::UINT8, px8.data())
                                     : out->write_image(OIIO::TypeDesc::FLOAT, rgba);
                bool closed = out->close();
                if (!wrote || !closed)
                    set_err(err, errlen, "%s: write failed: %s", path,
                            one_line(out->geterror()).c_str());
                else
                    ok = true;
            }
        }
    }
    if (!ok) {
        std::remove(tmp.c_str());
        return -1;
    }
    return nacre_temp_commit(tmp.c_str(), path, err, errlen) ? 0 : -1; // removes tmp on failure
}

} // namespace

extern "C" {

int nacre_io_image_write_rgbaf(const char *path, int w, int h, const float *rgba, char *err,
                               size_t errlen)
{
    return guarded(path, err, errlen, [&]() { return write_impl(path, w, h, rgba, err, errlen); });
}

} // extern "C"
