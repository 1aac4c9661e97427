// The OpenEXR header check, before OpenImageIO opens an EXR file.
//
// OpenEXR trusts the sizes in a header: an attribute claiming 2 GB makes it allocate and read
// 2 GB (the texture fuzzer found such a file; docs/stability.md has the record), and a large
// image cut into tiny tiles makes its offset table huge. So the headers are walked here first:
// every attribute must fit in the file, the data window must pass check_size, and the chunk
// offset table the header implies (8 bytes per chunk) must fit in the file. Files that are not
// EXR pass untouched.
#include "image_io.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

namespace {

uint32_t le32(const unsigned char *p)
{
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

} // namespace

namespace nacre_io {

bool exr_precheck(const char *path, char *err, size_t errlen)
{
    std::unique_ptr<FILE, int (*)(FILE *)> f(std::fopen(path, "rb"), std::fclose);
    if (!f) return true;
    unsigned char h[8];
    if (std::fread(h, 1, 8, f.get()) != 8 || std::memcmp(h, "v/1\x01", 4) != 0) return true;
    if (std::fseek(f.get(), 0, SEEK_END) != 0) return true;
    const long long size = std::ftell(f.get());
    std::fseek(f.get(), 8, SEEK_SET);
    const uint32_t flags = le32(h + 4);
    const bool multipart = flags & 0x1000, tiled_file = flags & 0x200;
    const size_t name_max = (flags & 0x400) ? 256 : 32;
    long long at = 8, chunks = 0;
    // Reads a NUL-terminated name of at most name_max bytes.
    auto read_name = [&](std::string *out) {
        out->clear();
        for (;;) {
            int c = std::fgetc(f.get());
            if (c == EOF || out->size() >= name_max) return false;
            at++;
            if (c == 0) return true;
            out->push_back(char(c));
        }
    };
    for (int part = 0;; part++) {
        long long w = -1, h_px = -1, tx = 0, ty = 0, chunk_count = -1;
        int compression = 0;
        bool tiled = tiled_file, any = false;
        for (;;) {
            std::string name, type;
            if (!read_name(&name)) {
                set_err(err, errlen, "%s: corrupt EXR: header %d is cut off or has a name longer than "
                        "%zu bytes", path, part, name_max - 1);
                return false;
            }
            if (name.empty()) break;
            any = true;
            unsigned char sz[4];
            if (!read_name(&type) || std::fread(sz, 1, 4, f.get()) != 4) {
                set_err(err, errlen, "%s: corrupt EXR: attribute '%s' is cut off", path, name.c_str());
                return false;
            }
            at += 4;
            const long long n = int32_t(le32(sz));
            if (n < 0 || n > size - at) {
                set_err(err, errlen, "%s: corrupt EXR: attribute '%s' claims %lld bytes, the file has "
                        "%lld left", path, name.c_str(), n, size - at);
                return false;
            }
            unsigned char v[16] = {0};
            const size_t keep = size_t(std::min<long long>(n, 16));
            if (std::fread(v, 1, keep, f.get()) != keep || std::fseek(f.get(), long(at + n), SEEK_SET) != 0) {
                set_err(err, errlen, "%s: cannot read: %s", path, std::strerror(errno));
                return false;
            }
            at += n;
            if (name == "dataWindow" && type == "box2i" && n == 16) {
                w = (long long)int32_t(le32(v + 8)) - int32_t(le32(v)) + 1;
                h_px = (long long)int32_t(le32(v + 12)) - int32_t(le32(v + 4)) + 1;
            } else if (name == "tiles" && type == "tiledesc" && n >= 8) {
                tx = le32(v), ty = le32(v + 4);
            } else if (name == "compression" && n == 1) {
                compression = v[0];
            } else if (name == "chunkCount" && n == 4) {
                chunk_count = int32_t(le32(v));
            } else if (name == "type" && type == "string") {
                tiled = std::memcmp(v, "tiledimage", std::min<size_t>(keep, 10)) == 0 && n >= 10;
            }
        }
        if (!any) break; // the empty header that ends a multipart file
        if (w < 0 || h_px < 0) {
            set_err(err, errlen, "%s: corrupt EXR: header %d has no data window", path, part);
            return false;
        }
        if (!check_size(path, w, h_px, err, errlen)) return false;
        // The fewest chunks this part can have: its level-0 tiles, or its scanline blocks.
        static const int lines[10] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
        long long least = chunk_count >= 0 ? chunk_count : 0;
        if (tiled) {
            if (tx < 1 || ty < 1) {
                set_err(err, errlen, "%s: corrupt EXR: tiles of %lldx%lld pixels", path, tx, ty);
                return false;
            }
            least = std::max(least, ((w + tx - 1) / tx) * ((h_px + ty - 1) / ty));
        } else {
            least = std::max(least, (h_px + lines[compression < 10 ? compression : 9] - 1) /
                                        lines[compression < 10 ? compression : 9]);
        }
        chunks += least;
        if (!multipart) break;
    }
    if (chunks * 8 > size - at) {
        set_err(err, errlen, "%s: corrupt EXR: the header implies at least %lld chunks, more than "
                "the file's %lld bytes can hold", path, chunks, size);
        return false;
    }
    return true;
}

} // namespace nacre_io
