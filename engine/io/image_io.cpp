// OpenImageIO behind the plain C calls of io.h. Nothing here throws past the boundary, prints,
// or keeps state between calls.
#include "io.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cctype>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace {

// Checked against the header before any pixel memory is allocated, so a hostile or broken
// header cannot make us allocate gigabytes.
constexpr int kMaxSide = 16384;
constexpr long long kMaxPixels = 1LL << 28;

__attribute__((format(printf, 3, 4))) void set_err(char *err, size_t errlen, const char *fmt, ...)
{
    if (!err || errlen == 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

// OIIO messages can span lines; one line reads better inside our "path: why" messages.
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

// ---- PNG structure check ----
// OIIO 2.4's PNG reader lets libpng print "libpng error: ..." to stderr on a corrupt or
// truncated file before it reports the failure. The engine must not print, so PNG files are
// checked here first for everything libpng treats as fatal when reading (its benign errors and
// warnings stay silent): the chunk structure and CRCs, the IHDR fields and size limits, the
// palette, unknown critical chunks, chunk lengths, and for a whole read the image data itself:
// the zlib stream inflates without error to at least every row, and every row has a valid
// filter type. That also yields clearer messages.

struct Crc32Table {
    uint32_t v[256];
    constexpr Crc32Table() : v()
    {
        for (uint32_t n = 0; n < 256; n++) {
            uint32_t c = n;
            for (int k = 0; k < 8; k++) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
            v[n] = c;
        }
    }
};
constexpr Crc32Table kCrc;

uint32_t crc_update(uint32_t c, const unsigned char *d, size_t n)
{
    for (size_t i = 0; i < n; i++) c = kCrc.v[(c ^ d[i]) & 0xff] ^ (c >> 8);
    return c;
}

uint32_t be32(const unsigned char *p)
{
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}

// libpng's default limit on any chunk but IDAT (PNG_USER_CHUNK_MALLOC_MAX).
constexpr uint32_t kPngChunkMax = 8000000;

struct PngHeader {
    uint32_t w = 0, h = 0;
    int depth = 0, ctype = 0, interlace = 0, channels = 0;
};

bool png_ihdr(const char *path, const unsigned char *d, uint32_t len, PngHeader *hd, char *err,
              size_t errlen)
{
    if (len != 13) {
        set_err(err, errlen, "%s: corrupt PNG: IHDR has %u bytes, not 13", path, len);
        return false;
    }
    hd->w = be32(d);
    hd->h = be32(d + 4);
    hd->depth = d[8];
    hd->ctype = d[9];
    hd->interlace = d[12];
    const int b = hd->depth;
    bool ok = false;
    switch (hd->ctype) {
    case 0: ok = b == 1 || b == 2 || b == 4 || b == 8 || b == 16, hd->channels = 1; break;
    case 3: ok = b == 1 || b == 2 || b == 4 || b == 8, hd->channels = 1; break;
    case 2: ok = b == 8 || b == 16, hd->channels = 3; break;
    case 4: ok = b == 8 || b == 16, hd->channels = 2; break;
    case 6: ok = b == 8 || b == 16, hd->channels = 4; break;
    }
    if (!ok) {
        set_err(err, errlen, "%s: corrupt PNG: invalid IHDR: bit depth %d with colour type %d",
                path, b, hd->ctype);
        return false;
    }
    if (d[10] != 0 || d[11] != 0 || hd->interlace > 1) {
        set_err(err, errlen, "%s: corrupt PNG: invalid IHDR: compression %d, filter %d, "
                "interlace %d", path, d[10], d[11], hd->interlace);
        return false;
    }
    return check_size(path, hd->w, hd->h, err, errlen);
}

// Walks the rows of the inflated image data (per Adam7 pass when interlaced), checking each
// row's filter type byte.
struct PngRows {
    std::vector<std::pair<uint64_t, uint64_t>> passes; // rows, bytes per row with filter byte
    size_t pass = 0;
    uint64_t row = 0, at = 0;
    bool bad_filter = false;

    explicit PngRows(const PngHeader &h)
    {
        static const int x0[7] = {0, 4, 0, 2, 0, 1, 0}, dx[7] = {8, 8, 4, 4, 2, 2, 1};
        static const int y0[7] = {0, 0, 4, 0, 2, 0, 1}, dy[7] = {8, 8, 8, 4, 4, 2, 2};
        const uint64_t bpp = uint64_t(h.channels) * uint64_t(h.depth);
        for (int p = 0; p < (h.interlace ? 7 : 1); p++) {
            uint64_t cols = h.interlace ? (h.w + dx[p] - 1 - x0[p]) / dx[p] : h.w;
            uint64_t rows = h.interlace ? (h.h + dy[p] - 1 - y0[p]) / dy[p] : h.h;
            if (h.interlace && (h.w <= uint32_t(x0[p]) || h.h <= uint32_t(y0[p]))) cols = rows = 0;
            if (cols && rows) passes.emplace_back(rows, 1 + (cols * bpp + 7) / 8);
        }
    }
    bool done() const { return pass >= passes.size(); }
    void feed(const unsigned char *d, size_t n)
    {
        while (n > 0 && !done()) {
            if (at == 0 && d[0] > 4) bad_filter = true;
            uint64_t take = std::min<uint64_t>(n, passes[pass].second - at);
            d += take, n -= size_t(take), at += take;
            if (at == passes[pass].second) {
                at = 0;
                if (++row == passes[pass].first) row = 0, pass++;
            }
        }
    }
    uint64_t rows_done() const
    {
        uint64_t r = row;
        for (size_t p = 0; p < pass && p < passes.size(); p++) r += passes[p].first;
        return r;
    }
    uint64_t rows_total() const
    {
        uint64_t r = 0;
        for (const auto &p : passes) r += p.first;
        return r;
    }
};

struct Inflater {
    z_stream z{};
    bool live = false, ended = false;
    Inflater() { live = inflateInit(&z) == Z_OK; }
    ~Inflater()
    {
        if (live) inflateEnd(&z);
    }
    // Feeds compressed bytes; returns false with a zlib message on corrupt data.
    bool feed(const unsigned char *d, size_t n, PngRows &rows, const char **why)
    {
        unsigned char out[1 << 14];
        z.next_in = const_cast<unsigned char *>(d);
        z.avail_in = uInt(n);
        while (z.avail_in > 0 && !ended && !rows.done()) {
            z.next_out = out;
            z.avail_out = sizeof out;
            const uInt in_before = z.avail_in;
            int r = inflate(&z, Z_NO_FLUSH);
            rows.feed(out, sizeof out - z.avail_out);
            if (r == Z_STREAM_END) ended = true;
            else if (r != Z_OK && r != Z_BUF_ERROR) {
                *why = z.msg ? z.msg : "invalid compressed data";
                return false;
            } else if (z.avail_in == in_before && z.avail_out == sizeof out) {
                break; // no progress possible; the row count decides at IEND
            }
        }
        return true;
    }
};

// Walks the chunks of a PNG file: up to the first IDAT when !whole (all a header read
// touches), else to IEND. Files that are not PNG pass untouched, for OIIO to judge.
bool png_precheck(const char *path, bool whole, char *err, size_t errlen)
{
    std::unique_ptr<FILE, int (*)(FILE *)> f(std::fopen(path, "rb"), std::fclose);
    if (!f) return true; // OIIO reports why it cannot open
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char h[8];
    if (std::fread(h, 1, 8, f.get()) != 8 || std::memcmp(h, sig, 4) != 0) return true;
    if (std::memcmp(h, sig, 8) != 0) { // libpng: "PNG file corrupted by ASCII conversion"
        set_err(err, errlen, "%s: corrupt PNG: the signature is damaged (line endings converted?)",
                path);
        return false;
    }
    std::vector<unsigned char> buf(1 << 16);
    PngHeader hd;
    std::vector<std::pair<long long, uint32_t>> idats; // data offset and length of each IDAT
    bool have_plte = false, idat_seen = false, idat_over = false;
    long long at = 8;
    for (bool first = true;; first = false) {
        size_t got = std::fread(h, 1, 8, f.get());
        if (got == 0) {
            set_err(err, errlen, "%s: truncated PNG: the file ends after %lld bytes without an "
                    "IEND chunk", path, at);
            return false;
        }
        if (got < 8) {
            set_err(err, errlen, "%s: truncated PNG: chunk header at byte %lld is cut off", path, at);
            return false;
        }
        const uint32_t len = be32(h);
        char type[5] = {char(h[4]), char(h[5]), char(h[6]), char(h[7]), 0};
        for (int k = 0; k < 4; k++)
            if (!std::isalpha(static_cast<unsigned char>(type[k]))) {
                set_err(err, errlen, "%s: corrupt PNG: invalid chunk type at byte %lld", path, at);
                return false;
            }
        const bool is_idat = std::strcmp(type, "IDAT") == 0, is_ihdr = std::strcmp(type, "IHDR") == 0;
        const bool is_plte = std::strcmp(type, "PLTE") == 0, is_iend = std::strcmp(type, "IEND") == 0;
        if (len > 0x7fffffffu) {
            set_err(err, errlen, "%s: corrupt PNG: chunk '%s' at byte %lld claims %u bytes", path,
                    type, at, len);
            return false;
        }
        if (first && !is_ihdr) {
            set_err(err, errlen, "%s: corrupt PNG: the first chunk is '%s', not IHDR", path, type);
            return false;
        }
        if (!first && is_ihdr) {
            set_err(err, errlen, "%s: corrupt PNG: a second IHDR chunk at byte %lld", path, at);
            return false;
        }
        // Bit 5 of the first letter clear (upper case) marks a chunk a reader must understand.
        if (!(type[0] & 0x20) && !is_ihdr && !is_plte && !is_idat && !is_iend) {
            set_err(err, errlen, "%s: unsupported PNG: unknown critical chunk '%s' at byte %lld",
                    path, type, at);
            return false;
        }
        uint64_t limit = kPngChunkMax;
        if (is_idat) { // libpng's bound: the raw image size plus deflate overhead
            uint64_t row = uint64_t(hd.w) * uint64_t(hd.channels) * (hd.depth > 8 ? 2 : 1) + 1 +
                           (hd.interlace ? 6 : 0);
            uint64_t idat = uint64_t(hd.h) * row;
            idat += 6 + 5 * (idat / std::min<uint64_t>(row, 32566) + 1);
            limit = std::max<uint64_t>(limit, std::min<uint64_t>(idat, 0x7fffffffu));
        }
        if (len > limit) {
            set_err(err, errlen, "%s: corrupt PNG: chunk '%s' at byte %lld is too large (%u bytes)",
                    path, type, at, len);
            return false;
        }
        if (is_idat) {
            if (hd.ctype == 3 && !have_plte) {
                set_err(err, errlen, "%s: corrupt PNG: a palette image without a PLTE chunk before "
                        "its image data", path);
                return false;
            }
            if (idat_over) {
                set_err(err, errlen, "%s: corrupt PNG: IDAT chunks are not consecutive (byte %lld)",
                        path, at);
                return false;
            }
            if (!whole) return true;
            idats.emplace_back(at + 8, len);
            idat_seen = true;
        } else if (idat_seen) {
            idat_over = true;
        }
        uint32_t crc = crc_update(0xffffffffu, h + 4, 4);
        std::vector<unsigned char> small; // IHDR and PLTE are inspected whole
        for (uint32_t left = len; left > 0;) {
            size_t want = std::min<size_t>(left, buf.size());
            size_t n = std::fread(buf.data(), 1, want, f.get());
            crc = crc_update(crc, buf.data(), n);
            if (n < want) {
                set_err(err, errlen, "%s: truncated PNG: chunk '%s' at byte %lld needs %u bytes, "
                        "the file ends first", path, type, at, len);
                return false;
            }
            if (is_ihdr || is_plte) small.insert(small.end(), buf.data(), buf.data() + n);
            left -= uint32_t(n);
        }
        unsigned char c[4];
        if (std::fread(c, 1, 4, f.get()) != 4) {
            set_err(err, errlen, "%s: truncated PNG: chunk '%s' at byte %lld has no CRC", path,
                    type, at);
            return false;
        }
        if (be32(c) != (crc ^ 0xffffffffu)) {
            set_err(err, errlen, "%s: corrupt PNG: CRC mismatch in chunk '%s' at byte %lld", path,
                    type, at);
            return false;
        }
        if (is_ihdr && !png_ihdr(path, small.data(), len, &hd, err, errlen)) return false;
        if (is_plte && hd.ctype == 3 && !have_plte) {
            // libpng clips a palette longer than the bit depth allows; only these are fatal.
            if (len == 0 || len % 3 != 0 || len > 3 * 256) {
                set_err(err, errlen, "%s: corrupt PNG: invalid PLTE (%u bytes)", path, len);
                return false;
            }
        }
        have_plte = have_plte || is_plte;
        if (is_iend) break;
        at += 12 + (long long)len;
    }
    if (!idat_seen) {
        set_err(err, errlen, "%s: corrupt PNG: no image data (IDAT)", path);
        return false;
    }
    // Every chunk is intact; now the image data, in a second pass over the IDAT chunks.
    PngRows rows(hd);
    Inflater zin;
    if (!zin.live) {
        set_err(err, errlen, "%s: out of memory", path);
        return false;
    }
    for (const auto &span : idats) {
        if (std::fseek(f.get(), long(span.first), SEEK_SET) != 0) {
            set_err(err, errlen, "%s: cannot read: %s", path, std::strerror(errno));
            return false;
        }
        for (uint32_t left = span.second; left > 0 && !rows.done() && !zin.ended;) {
            size_t n = std::fread(buf.data(), 1, std::min<size_t>(left, buf.size()), f.get());
            if (n == 0) {
                set_err(err, errlen, "%s: cannot read: the file changed while being read", path);
                return false;
            }
            const char *why = nullptr;
            if (!zin.feed(buf.data(), n, rows, &why)) {
                set_err(err, errlen, "%s: corrupt PNG: bad compressed image data (%s)", path, why);
                return false;
            }
            if (rows.bad_filter) {
                set_err(err, errlen, "%s: corrupt PNG: invalid row filter type", path);
                return false;
            }
            left -= uint32_t(n);
        }
    }
    if (!rows.done()) {
        set_err(err, errlen, "%s: truncated PNG: the image data ends after %llu of %llu rows",
                path, (unsigned long long)rows.rows_done(), (unsigned long long)rows.rows_total());
        return false;
    }
    return true;
}

// ---- OpenEXR header check ----
// OpenEXR trusts the sizes in a header: an attribute claiming 2 GB makes it allocate and read
// 2 GB (a 577-byte file found by the texture fuzzer took 20 s and 2 GB of memory), and a large
// image cut into tiny tiles makes its offset table huge. So the headers are walked here first:
// every attribute must fit in the file, the data window must pass check_size, and the chunk
// offset table the header implies (8 bytes per chunk) must fit in the file. Files that are not
// EXR pass untouched.

uint32_t le32(const unsigned char *p)
{
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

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

// Opens the header and validates it. Alpha is kept unassociated: OIIO would otherwise
// premultiply PNG/TIFF colour by alpha on read, and we promise values as stored.
std::unique_ptr<OIIO::ImageInput> open_checked(const char *path, bool whole, char *err,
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
    if (!png_precheck(path, whole, err, errlen) || !exr_precheck(path, err, errlen)) return nullptr;
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
        set_err(err, errlen, "%s: cannot read image: %s", path, one_line(OIIO::geterror()).c_str());
        return nullptr;
    }
    const OIIO::ImageSpec &s = in->spec();
    if (s.depth > 1) {
        set_err(err, errlen, "%s: volume images (depth %d) are not supported", path, s.depth);
        return nullptr;
    }
    if (s.nchannels <= 0) {
        set_err(err, errlen, "%s: image has no channels", path);
        return nullptr;
    }
    if (!check_size(path, s.width, s.height, err, errlen)) return nullptr;
    return in;
}

// Reads the first min(channels, 4) channels of subimage 0 as float.
bool read_float(const char *path, std::vector<float> &px, int *w, int *h, int *nch, int *nfile,
                bool *is_float, char *err, size_t errlen)
{
    auto in = open_checked(path, true, err, errlen);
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

uint8_t to_u8(float v)
{
    if (!(v > 0.0f)) return 0; // also NaN
    if (v >= 1.0f) return 255;
    return uint8_t(std::lround(double(v) * 255.0));
}

// The exact piecewise sRGB OETF (IEC 61966-2-1), linear -> encoded.
float srgb_encode(float v)
{
    if (!(v > 0.0f)) return 0.0f; // also NaN
    if (v >= 1.0f) return 1.0f;
    double x = v;
    return float(x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055);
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

// Reserves a fresh temporary name beside the target, ending in the real extension so OIIO
// picks the same format: "dir/.out.png.tmp<pid>-<n>.png". O_EXCL keeps concurrent writers
// apart; mode 0666 lets the umask decide the final file's permissions as for a plain create.
bool reserve_temp(const std::string &path, const std::string &ext, std::string *tmp, char *err,
                  size_t errlen)
{
    size_t slash = path.find_last_of('/');
    std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
    int last_errno = 0;
    for (int n = 0; n < 100; n++) {
        std::string t = dir + "." + base + ".tmp" + std::to_string(long(getpid())) + "-" +
                        std::to_string(n) + "." + ext;
        int fd = ::open(t.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            ::close(fd);
            *tmp = t;
            return true;
        }
        last_errno = errno;
        if (last_errno != EEXIST) break;
    }
    set_err(err, errlen, "%s: cannot create a temporary file in '%s': %s", path.c_str(),
            dir.empty() ? "." : dir.c_str(), std::strerror(last_errno));
    return false;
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

    std::string tmp;
    if (!reserve_temp(spath, ext, &tmp, err, errlen)) return -1;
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
    if (ok && std::rename(tmp.c_str(), path) != 0) {
        set_err(err, errlen, "%s: cannot replace the file: %s", path, std::strerror(errno));
        ok = false;
    }
    if (!ok) std::remove(tmp.c_str());
    return ok ? 0 : -1;
}

int load_rgbaf_impl(const char *path, float **out, int *out_w, int *out_h, int *channels,
                    int *is_float, char *err, size_t errlen)
{
    std::vector<float> px;
    int w = 0, h = 0, nch = 0, nfile = 0;
    bool flt = false;
    if (!read_float(path, px, &w, &h, &nch, &nfile, &flt, err, errlen)) return -1;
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

int load_rgba8_impl(const char *path, int want_w, int want_h, uint8_t **out, int *out_w,
                    int *out_h, char *err, size_t errlen)
{
    std::vector<float> px;
    int w = 0, h = 0, nch = 0, nfile = 0;
    if (!read_float(path, px, &w, &h, &nch, &nfile, nullptr, err, errlen)) return -1;
    if (want_w > 0 && want_h > 0 && (want_w != w || want_h != h)) {
        if (!check_size(path, want_w, want_h, err, errlen)) return -1;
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

} // namespace

extern "C" {

int nacre_io_image_info(const char *path, int *width, int *height, int *channels, char *err,
                        size_t errlen)
{
    return guarded(path, err, errlen, [&]() {
        auto in = open_checked(path, false, err, errlen);
        if (!in) return -1;
        const OIIO::ImageSpec &s = in->spec();
        if (width) *width = s.width;
        if (height) *height = s.height;
        if (channels) *channels = s.nchannels;
        in->close();
        return 0;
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
        return load_rgba8_impl(path, want_w, want_h, out, out_w, out_h, err, errlen);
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
        return load_rgbaf_impl(path, out, out_w, out_h, channels, is_float, err, errlen);
    });
}

int nacre_io_image_load_rgbaf(const char *path, float **out, int *out_w, int *out_h, int *channels,
                              char *err, size_t errlen)
{
    return nacre_io_image_load_rgbaf_ex(path, out, out_w, out_h, channels, nullptr, err, errlen);
}

int nacre_io_image_write_rgbaf(const char *path, int w, int h, const float *rgba, char *err,
                               size_t errlen)
{
    return guarded(path, err, errlen, [&]() { return write_impl(path, w, h, rgba, err, errlen); });
}

} // extern "C"
