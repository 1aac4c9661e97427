// Reading images through OpenImageIO: the header checks first, then the pixels as float.
#include "io.h"
#include "image_io.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <sys/stat.h>

#include <cerrno>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <memory>
#include <vector>

using namespace nacre_io;

namespace {

// Where an image comes from: a file, or encoded bytes in memory (an embedded glTF image) read
// through an OIIO memory proxy, which must outlive the ImageInput.
struct Source {
    const char *path; // the file, or the name messages use for memory
    const void *data;
    size_t size;
    std::unique_ptr<OIIO::Filesystem::IOMemReader> proxy;
    explicit Source(const char *p, const void *d = nullptr, size_t n = 0) : path(p), data(d), size(n) {}
};

// The format of encoded bytes, from their signature, as the file name OIIO picks a reader by:
// glTF embeds PNG and JPEG only.
const char *memory_name(const Source &src)
{
    const unsigned char *d = static_cast<const unsigned char *>(src.data);
    if (src.size >= 8 && std::memcmp(d, "\x89PNG", 4) == 0) return "embedded.png";
    if (src.size >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF) return "embedded.jpg";
    return nullptr;
}

std::unique_ptr<OIIO::ImageInput> open_memory(Source &src, bool whole, const OIIO::ImageSpec &config, char *err,
                                              size_t errlen)
{
    const char *path = src.path;
    if (!src.data || src.size == 0) {
        set_err(err, errlen, "%s: cannot read image: no bytes", path);
        return nullptr;
    }
    const char *name = memory_name(src);
    if (!name) {
        set_err(err, errlen, "%s: cannot read image: not a PNG or JPEG", path);
        return nullptr;
    }
    char why[256];
    if (!within_file_cap(src.size, why, sizeof why)) {
        set_err(err, errlen, "%s: cannot read image: %s", path, why);
        return nullptr;
    }
    std::unique_ptr<FILE, int (*)(FILE *)> f(fmemopen(const_cast<void *>(src.data), src.size, "rb"), std::fclose);
    if (!f) {
        set_err(err, errlen, "%s: out of memory", path);
        return nullptr;
    }
    if (!png_precheck_stream(f.get(), path, whole, err, errlen)) return nullptr;
    src.proxy.reset(new OIIO::Filesystem::IOMemReader(src.data, src.size));
    // The proxy goes in the config too: a reader opened with a config takes its proxy from there.
    OIIO::ImageSpec with_proxy = config;
    void *proxy = src.proxy.get();
    with_proxy.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    auto in = OIIO::ImageInput::open(name, &with_proxy, src.proxy.get());
    if (!in) set_err(err, errlen, "%s: cannot read image: %s", path, one_line(OIIO::geterror()).c_str());
    return in;
}

std::unique_ptr<OIIO::ImageInput> open_file(const char *path, bool whole, const OIIO::ImageSpec &config, char *err,
                                            size_t errlen)
{
    if (!path || !*path) {
        set_err(err, errlen, "no image path given");
        return nullptr;
    }
    // Only regular files: OIIO would read /dev/zero forever and wait on a FIFO for a writer.
    struct stat st;
    if (::stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        set_err(err, errlen, "%s: cannot read image: %s", path,
                S_ISDIR(st.st_mode) ? "it is a directory" : "not a regular file");
        return nullptr;
    }
    char why[256];
    if (::stat(path, &st) == 0 && !within_file_cap((unsigned long long)st.st_size, why, sizeof why)) {
        set_err(err, errlen, "%s: cannot read image: %s", path, why);
        return nullptr;
    }
    // The reader from the first bytes, and only that one: OIIO alone tries every reader it has on
    // a file it does not know (the DICOM one reads it whole), which took seconds per 64 MB.
    unsigned char head[32];
    size_t got = 0;
    if (FILE *f = std::fopen(path, "rb")) {
        got = std::fread(head, 1, sizeof head, f);
        std::fclose(f);
    } else {
        set_err(err, errlen, "%s: cannot read image: %s", path, std::strerror(errno));
        return nullptr;
    }
    const char *format = sniff_format(head, got);
    if (!format) {
        set_err(err, errlen, "%s: cannot read image: %s (nacre reads %s)", path,
                got ? "not an image format nacre reads" : "the file is empty", kAcceptedFormats);
        return nullptr;
    }
    // A PNG's size is in its first chunk: the caps before the check inflates the whole stream.
    if (got >= 24 && !std::strcmp(format, "png") && !std::memcmp(head + 12, "IHDR", 4)) {
        auto be32 = [&](int o) { return (long long)head[o] << 24 | head[o + 1] << 16 | head[o + 2] << 8 | head[o + 3]; };
        if (!check_size(path, be32(16), be32(20), err, errlen) || !check_decoded(path, be32(16), be32(20), err, errlen))
            return nullptr;
    }
    if (!png_precheck(path, whole, err, errlen) || !exr_precheck(path, err, errlen)) return nullptr;
    auto in = OIIO::ImageInput::create(format);
    OIIO::ImageSpec spec;
    if (!in || !in->open(path, spec, config)) {
        set_err(err, errlen, "%s: cannot read image: %s", path,
                one_line(in ? in->geterror() : OIIO::geterror()).c_str());
        return nullptr;
    }
    return in;
}

// Opens the header and validates it. Alpha is kept unassociated: OIIO would otherwise
// premultiply PNG/TIFF colour by alpha on read, and we promise values as stored.
std::unique_ptr<OIIO::ImageInput> open_checked(Source &src, bool whole, char *err, size_t errlen)
{
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = src.data || src.size ? open_memory(src, whole, config, err, errlen)
                                   : open_file(src.path, whole, config, err, errlen);
    if (!in) return nullptr;
    const char *path = src.path;
    const OIIO::ImageSpec &s = in->spec();
    if (s.depth > 1) {
        set_err(err, errlen, "%s: volume images (depth %d) are not supported", path, s.depth);
        return nullptr;
    }
    if (s.nchannels <= 0) {
        set_err(err, errlen, "%s: image has no channels", path);
        return nullptr;
    }
    if (!check_size(path, s.width, s.height, err, errlen) || !check_decoded(path, s.width, s.height, err, errlen))
        return nullptr;
    return in;
}

// Reads the first min(channels, 4) channels of subimage 0 as float.
bool read_float(Source &src, std::vector<float> &px, int *w, int *h, int *nch, int *nfile,
                bool *is_float, char *err, size_t errlen)
{
    const char *path = src.path;
    auto in = open_checked(src, true, err, errlen);
    if (!in) return false;
    const OIIO::ImageSpec spec = in->spec();
    *w = spec.width;
    *h = spec.height;
    *nfile = spec.nchannels;
    *nch = std::min(spec.nchannels, 4);
    if (is_float) *is_float = spec.format.is_floating_point();
    px.resize(size_t(*w) * size_t(*h) * size_t(*nch));
    if (!in->read_image(0, 0, 0, *nch, OIIO::TypeDesc::FLOAT, px.data())) {
        set_err(err, errlen, "%s: cannot read pixels: %s", path, one_line(in->geterror()).c_str());
        in->close();
        return false;
    }
    in->close();
    return true;
}

// Grey -> rgb, grey+alpha -> rgb+alpha, missing alpha -> 1.
void expand_rgba(const float *src, int nch, size_t npix, float *dst)
{
    for (size_t i = 0; i < npix; i++) {
        const float *s = src + i * size_t(nch);
        float *d = dst + i * 4;
        switch (nch) {
        case 1: d[0] = d[1] = d[2] = s[0]; d[3] = 1.0f; break;
        case 2: d[0] = d[1] = d[2] = s[0]; d[3] = s[1]; break;
        case 3: d[0] = s[0]; d[1] = s[1]; d[2] = s[2]; d[3] = 1.0f; break;
        default: d[0] = s[0]; d[1] = s[1]; d[2] = s[2]; d[3] = s[3]; break;
        }
    }
}

int load_rgbaf_impl(Source &src, float **out, int *out_w, int *out_h, int *channels,
                    int *is_float, char *err, size_t errlen)
{
    std::vector<float> px;
    int w = 0, h = 0, nch = 0, nfile = 0;
    bool flt = false;
    const char *path = src.path;
    if (!read_float(src, px, &w, &h, &nch, &nfile, &flt, err, errlen)) return -1;
    const size_t npix = size_t(w) * size_t(h);
    float *rgba = static_cast<float *>(std::malloc(npix * 4 * sizeof(float)));
    if (!rgba) {
        set_err(err, errlen, "%s: out of memory for %dx%d pixels", path, w, h);
        return -1;
    }
    expand_rgba(px.data(), nch, npix, rgba);
    *out = rgba;
    *out_w = w;
    *out_h = h;
    if (channels) *channels = nfile;
    if (is_float) *is_float = flt ? 1 : 0;
    return 0;
}

int load_rgba8_impl(Source &src, int want_w, int want_h, uint8_t **out, int *out_w,
                    int *out_h, char *err, size_t errlen)
{
    std::vector<float> px;
    int w = 0, h = 0, nch = 0, nfile = 0;
    const char *path = src.path;
    if (!read_float(src, px, &w, &h, &nch, &nfile, nullptr, err, errlen)) return -1;
    if (want_w > 0 && want_h > 0 && (want_w != w || want_h != h)) {
        if (!check_size(path, want_w, want_h, err, errlen) || !check_decoded(path, want_w, want_h, err, errlen))
            return -1;
        OIIO::ImageBuf src(OIIO::ImageSpec(w, h, nch, OIIO::TypeDesc::FLOAT), px.data());
        OIIO::ROI roi(0, want_w, 0, want_h, 0, 1, 0, nch);
        OIIO::ImageBuf dst = OIIO::ImageBufAlgo::resize(src, "", 0.0f, roi);
        if (dst.has_error()) {
            set_err(err, errlen, "%s: resize to %dx%d failed: %s", path, want_w, want_h,
                    one_line(dst.geterror()).c_str());
            return -1;
        }
        std::vector<float> rs(size_t(want_w) * size_t(want_h) * size_t(nch));
        if (!dst.get_pixels(roi, OIIO::TypeDesc::FLOAT, rs.data())) {
            set_err(err, errlen, "%s: resize to %dx%d failed: %s", path, want_w, want_h,
                    one_line(dst.geterror()).c_str());
            return -1;
        }
        px.swap(rs);
        w = want_w;
        h = want_h;
    }
    const size_t npix = size_t(w) * size_t(h);
    std::vector<float> rgba(npix * 4);
    expand_rgba(px.data(), nch, npix, rgba.data());
    uint8_t *o = static_cast<uint8_t *>(std::malloc(npix * 4));
    if (!o) {
        set_err(err, errlen, "%s: out of memory for %dx%d pixels", path, w, h);
        return -1;
    }
    for (size_t i = 0; i < npix * 4; i++) o[i] = to_u8(rgba[i]);
    *out = o;
    *out_w = w;
    *out_h = h;
    return 0;
}

int info_impl(Source &src, int *width, int *height, int *channels, char *err, size_t errlen)
{
    auto in = open_checked(src, false, err, errlen);
    if (!in) return -1;
    const OIIO::ImageSpec &s = in->spec();
    if (width) *width = s.width;
    if (height) *height = s.height;
    if (channels) *channels = s.nchannels;
    in->close();
    return 0;
}

} // namespace

extern "C" {

int nacre_io_image_info(const char *path, int *width, int *height, int *channels, char *err,
                        size_t errlen)
{
    return guarded(path, err, errlen, [&]() {
        Source src{path};
        return info_impl(src, width, height, channels, err, errlen);
    });
}

int nacre_io_image_info_mem(const void *data, size_t size, const char *name, int *width, int *height, int *channels,
                            char *err, size_t errlen)
{
    if (!name) name = "embedded image";
    return guarded(name, err, errlen, [&]() {
        Source src{name, data, size};
        return info_impl(src, width, height, channels, err, errlen);
    });
}

int nacre_io_image_load_rgba8(const char *path, int want_w, int want_h, uint8_t **out, int *out_w,
                              int *out_h, char *err, size_t errlen)
{
    if (!out || !out_w || !out_h) {
        set_err(err, errlen, "nacre_io_image_load_rgba8: null output pointer");
        return -1;
    }
    *out = nullptr;
    return guarded(path, err, errlen, [&]() {
        Source src{path};
        return load_rgba8_impl(src, want_w, want_h, out, out_w, out_h, err, errlen);
    });
}

int nacre_io_image_load_rgba8_mem(const void *data, size_t size, const char *name, int want_w, int want_h,
                                  uint8_t **out, int *out_w, int *out_h, char *err, size_t errlen)
{
    if (!name) name = "embedded image";
    if (!out || !out_w || !out_h) {
        set_err(err, errlen, "nacre_io_image_load_rgba8_mem: null output pointer");
        return -1;
    }
    *out = nullptr;
    return guarded(name, err, errlen, [&]() {
        Source src{name, data, size};
        return load_rgba8_impl(src, want_w, want_h, out, out_w, out_h, err, errlen);
    });
}

int nacre_io_image_load_rgbaf_ex(const char *path, float **out, int *out_w, int *out_h,
                                 int *channels, int *is_float, char *err, size_t errlen)
{
    if (!out || !out_w || !out_h) {
        set_err(err, errlen, "nacre_io_image_load_rgbaf: null output pointer");
        return -1;
    }
    *out = nullptr;
    return guarded(path, err, errlen, [&]() {
        Source src{path};
        return load_rgbaf_impl(src, out, out_w, out_h, channels, is_float, err, errlen);
    });
}

int nacre_io_image_load_rgbaf(const char *path, float **out, int *out_w, int *out_h, int *channels,
                              char *err, size_t errlen)
{
    return nacre_io_image_load_rgbaf_ex(path, out, out_w, out_h, channels, nullptr, err, errlen);
}

} // extern "C"
