// Images held in memory (a glTF's embedded PNG or JPEG): written to a private temporary file
// and read through the file path, so they get the same header checks (image_png_check.cpp)
// and the same decoding as image files.
#include "io.h"
#include "image_io.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace nacre_io;

namespace {

struct TempImage {
    std::string path;
    ~TempImage()
    {
        if (!path.empty()) ::unlink(path.c_str());
    }
};

bool write_temp(const void *data, size_t size, TempImage &t, char *err, size_t errlen)
{
    if (!data || size == 0) {
        set_err(err, errlen, "embedded image: no bytes");
        return false;
    }
    const char *dir = std::getenv("TMPDIR");
    std::string tmpl = std::string(dir && *dir ? dir : "/tmp") + "/nacre-image-XXXXXX";
    int fd = ::mkstemp(&tmpl[0]);
    if (fd < 0) {
        set_err(err, errlen, "embedded image: cannot make a temporary file in %s", dir && *dir ? dir : "/tmp");
        return false;
    }
    t.path = tmpl;
    const unsigned char *p = static_cast<const unsigned char *>(data);
    size_t left = size;
    while (left > 0) {
        ssize_t n = ::write(fd, p, left);
        if (n <= 0) {
            ::close(fd);
            set_err(err, errlen, "embedded image: cannot write a temporary file");
            return false;
        }
        p += n, left -= size_t(n);
    }
    ::close(fd);
    return true;
}

} // namespace

extern "C" {

int nacre_io_image_info_mem(const void *data, size_t size, int *width, int *height, int *channels, char *err,
                            size_t errlen)
{
    return guarded("embedded image", err, errlen, [&]() {
        TempImage t;
        if (!write_temp(data, size, t, err, errlen)) return -1;
        return nacre_io_image_info(t.path.c_str(), width, height, channels, err, errlen);
    });
}

int nacre_io_image_load_rgba8_mem(const void *data, size_t size, int want_w, int want_h, uint8_t **out, int *out_w,
                                  int *out_h, char *err, size_t errlen)
{
    return guarded("embedded image", err, errlen, [&]() {
        TempImage t;
        if (!write_temp(data, size, t, err, errlen)) return -1;
        return nacre_io_image_load_rgba8(t.path.c_str(), want_w, want_h, out, out_w, out_h, err, errlen);
    });
}

} // extern "C"
