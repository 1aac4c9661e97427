// The PNG structure check, before OpenImageIO opens a PNG file.
//
// OIIO 2.4's PNG reader lets libpng print "libpng error: ..." to stderr on a corrupt or
// truncated file before it reports the failure. The engine must not print, so PNG files are
// checked here first for everything libpng treats as fatal when reading (its benign errors and
// warnings stay silent): the chunk structure and CRCs, the IHDR fields and size limits, the
// palette, unknown critical chunks, chunk lengths, and for a whole read the image data itself:
// the zlib stream inflates without error to at least every row, and every row has a valid
// filter type. That also yields clearer messages.
#include "image_io.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

namespace {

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
    return nacre_io::check_size(path, hd->w, hd->h, err, errlen);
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

} // namespace

namespace nacre_io {

// Walks the chunks of a PNG file: up to the first IDAT when !whole (all a header read
// touches), else to IEND. Files that are not PNG pass untouched, for OIIO to judge.
bool png_precheck(const char *path, bool whole, char *err, size_t errlen)
{
    std::unique_ptr<FILE, int (*)(FILE *)> f(std::fopen(path, "rb"), std::fclose);
    if (!f) return true; // OIIO reports why it cannot open
    return png_precheck_stream(f.get(), path, whole, err, errlen);
}

bool png_precheck_stream(FILE *fp, const char *path, bool whole, char *err, size_t errlen)
{
    std::unique_ptr<FILE, int (*)(FILE *)> f(fp, [](FILE *) { return 0; }); // the caller closes it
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

} // namespace nacre_io
