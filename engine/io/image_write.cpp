// Writing images through OpenImageIO: sRGB-encoded 8-bit or half-float EXR, encoded into memory
// and written with nacre_write_file_atomic (every write checked, then renamed over the target).
// Not through OIIO's own file output: its PNG writer reports success after short writes, so a
// full disk gave a truncated file and exit 0.
#include "io.h"
#include "image_io.h"

#include "nacre/util.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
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

// Encodes one image through the writer `name` picks, into `proxy` (memory) or, with none, the
// file `name`.
bool encode(const char *path, const std::string &name, const OIIO::ImageSpec &spec, OIIO::TypeDesc given,
            const void *pixels, OIIO::Filesystem::IOProxy *proxy, char *err, size_t errlen)
{
    auto out = OIIO::ImageOutput::create(name);
    if (!out) {
        set_err(err, errlen, "%s: no writer for '%s': %s", path, name.c_str(), one_line(OIIO::geterror()).c_str());
        return false;
    }
    if (proxy && (!out->supports("ioproxy") || !out->set_ioproxy(proxy))) {
        set_err(err, errlen, "%s: the writer for '%s' cannot encode to memory", path, name.c_str());
        return false;
    }
    if (!out->open(name, spec)) {
        set_err(err, errlen, "%s: cannot encode: %s", path, one_line(out->geterror()).c_str());
        return false;
    }
    bool wrote = out->write_image(given, pixels);
    bool closed = out->close();
    if (!wrote || !closed || (proxy && proxy->size() == 0)) {
        set_err(err, errlen, "%s: write failed: %s", path, one_line(out->geterror()).c_str());
        return false;
    }
    return true;
}

// TIFF: OIIO 2.4's TIFF writer leaves the directory out when it writes to memory, so it writes
// the temporary by name (libtiff checks its writes), which is then synced and read back whole
// before the rename: a short file cannot pass.
int write_tiff(const char *path, const std::string &ext, const OIIO::ImageSpec &spec, OIIO::TypeDesc given,
               const void *pixels, char *err, size_t errlen)
{
    std::vector<char> tmp_name(std::strlen(path) + ext.size() + 64);
    if (!nacre_temp_reserve(path, ext.c_str(), tmp_name.data(), tmp_name.size(), err, errlen)) return -1;
    const std::string tmp(tmp_name.data());
    bool ok = encode(path, tmp, spec, given, pixels, nullptr, err, errlen);
    if (ok) {
        int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
        ok = fd >= 0 && ::fsync(fd) == 0;
        if (fd >= 0 && ::close(fd) != 0) ok = false;
        if (!ok) set_err(err, errlen, "%s: write failed: %s", path, std::strerror(errno));
    }
    if (ok) {
        auto in = OIIO::ImageInput::open(tmp);
        std::vector<unsigned char> back(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels) * 4);
        ok = in && in->spec().width == spec.width && in->spec().height == spec.height &&
             in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, back.data());
        if (!ok) set_err(err, errlen, "%s: write failed: the written file does not read back", path);
    }
    if (!ok) {
        nacre_temp_discard(tmp.c_str());
        return -1;
    }
    return nacre_temp_commit(tmp.c_str(), path, err, errlen) ? 0 : -1;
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

    OIIO::ImageSpec spec(w, h, nch, is_exr ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
    // Our colour is not premultiplied; without this OIIO divides it by alpha on write.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    if (is_8bit) spec.attribute("oiio:ColorSpace", "sRGB");
    if (is_jpeg) spec.attribute("CompressionQuality", 95);
    const void *pixels = is_8bit ? static_cast<const void *>(px8.data()) : static_cast<const void *>(rgba);
    const OIIO::TypeDesc given = is_8bit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT;
    if (ext == "tif" || ext == "tiff") return write_tiff(path, ext, spec, given, pixels, err, errlen);

    // The name only picks the format; the bytes go to memory.
    OIIO::Filesystem::IOVecOutput encoded;
    if (!encode(path, "image." + ext, spec, given, pixels, &encoded, err, errlen)) return -1;
    const std::vector<unsigned char> &bytes = encoded.buffer();
    return nacre_write_file_atomic(path, ext.c_str(), bytes.data(), bytes.size(), err, errlen) ? 0 : -1;
}

} // namespace

extern "C" {

int nacre_io_image_write_rgbaf(const char *path, int w, int h, const float *rgba, char *err,
                               size_t errlen)
{
    return guarded(path, err, errlen, [&]() { return write_impl(path, w, h, rgba, err, errlen); });
}

} // extern "C"
