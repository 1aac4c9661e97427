// Internal to engine/io: what the image files share. image_io.cpp has the size limits and the
// small helpers; image_png_check.cpp and image_exr_check.cpp check headers before OpenImageIO
// sees them; image_read.cpp and image_write.cpp are the C entry points of io.h.
#ifndef NACRE_IMAGE_IO_H
#define NACRE_IMAGE_IO_H

#include "io_err.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

namespace nacre_io {

// Fails with a message when a w x h image is empty or over nacre's limits. Checked against
// the header before any pixel memory is allocated, so a hostile or broken header cannot make
// us allocate gigabytes.
bool check_size(const char *path, long long w, long long h, char *err, size_t errlen);

// Fails with a message naming the cap and its override when a w x h image, decoded as float
// RGBA, is over the decoded-pixel budget (nacre/util.h).
bool check_decoded(const char *path, long long w, long long h, char *err, size_t errlen);

// The reader for a file's first bytes, as the extension OIIO picks it by ("png"), or nullptr
// when they are no format nacre reads; kAcceptedFormats names those for messages.
const char *sniff_format(const unsigned char *b, size_t n);
extern const char *const kAcceptedFormats;

// OIIO messages can span lines; one line reads better inside our "path: why" messages.
std::string one_line(std::string s);

// [0, 1] -> 0..255, rounded; NaN and below 0 -> 0.
uint8_t to_u8(float v);

// Checks a PNG file for everything libpng treats as fatal, up to the first IDAT when !whole,
// else to IEND (image_png_check.cpp). Files that are not PNG pass.
bool png_precheck(const char *path, bool whole, char *err, size_t errlen);
// The same on an open stream (a file, or memory through fmemopen); `path` names it in messages.
bool png_precheck_stream(FILE *f, const char *path, bool whole, char *err, size_t errlen);

// Checks that an EXR file's headers fit in the file (image_exr_check.cpp). Files that are not
// EXR pass.
bool exr_precheck(const char *path, char *err, size_t errlen);

// Every entry point funnels through here so no C++ exception reaches C.
template <typename F> int guarded(const char *path, char *err, size_t errlen, F &&f)
{
    try {
        return f();
    } catch (const std::bad_alloc &) {
        set_err(err, errlen, "%s: out of memory", path ? path : "(null)");
    } catch (const std::exception &e) {
        set_err(err, errlen, "%s: %s", path ? path : "(null)", e.what());
    } catch (...) {
        set_err(err, errlen, "%s: unexpected error in the image library", path ? path : "(null)");
    }
    return -1;
}

} // namespace nacre_io

#endif
