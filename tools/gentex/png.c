/* PNG encoding: 8-bit, no interlace, every row with the Up filter or every row unfiltered,
 * whichever compresses smaller. The same pixels always give the same bytes. zlib's compress2
 * at a fixed level makes the bytes; the CRCs are zlib's too. */
#include <stdlib.h>
#include <string.h>

#include <zlib.h>

#include "gentex.h"

static int buf_reserve(buffer *b, size_t extra)
{
    if (b->len + extra <= b->cap)
        return 0;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + extra)
        cap *= 2;
    unsigned char *p = realloc(b->data, cap);
    if (!p)
        return -1;
    b->data = p;
    b->cap = cap;
    return 0;
}

int buf_put(buffer *b, const void *data, size_t len)
{
    if (buf_reserve(b, len))
        return -1;
    memcpy(b->data + b->len, data, len);
    b->len += len;
    return 0;
}

static int buf_put32(buffer *b, uint32_t v)
{
    unsigned char be[4] = {(unsigned char)(v >> 24), (unsigned char)(v >> 16), (unsigned char)(v >> 8),
                           (unsigned char)v};
    return buf_put(b, be, 4);
}

static int put_chunk(buffer *b, const char type[4], const unsigned char *data, size_t len)
{
    uLong crc = crc32(0L, (const Bytef *)type, 4);
    if (len)
        crc = crc32(crc, data, (uInt)len);
    if (buf_put32(b, (uint32_t)len) || buf_put(b, type, 4) || (len && buf_put(b, data, len)))
        return -1;
    return buf_put32(b, (uint32_t)crc);
}

/* Filtered scanlines (filter byte + row) compressed with zlib; NULL on failure. */
static unsigned char *deflate_rows(const image *img, int up, uLongf *out_len)
{
    size_t stride = (size_t)img->w * img->ch, raw_len = (stride + 1) * img->h;
    unsigned char *raw = malloc(raw_len);
    uLongf cap = compressBound((uLong)raw_len);
    unsigned char *z = malloc(cap);
    if (!raw || !z)
        goto fail;
    for (int y = 0; y < img->h; y++) {
        unsigned char *dst = raw + (stride + 1) * y;
        const unsigned char *row = img->px + stride * y;
        dst[0] = up ? 2 : 0;
        for (size_t i = 0; i < stride; i++)
            dst[1 + i] = (unsigned char)(row[i] - (up && y > 0 ? row[i - stride] : 0));
    }
    if (compress2(z, &cap, raw, (uLong)raw_len, 9) != Z_OK)
        goto fail;
    free(raw);
    *out_len = cap;
    return z;
fail:
    free(raw);
    free(z);
    return NULL;
}

int png_encode(const image *img, buffer *out)
{
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char colour_type[5] = {0, 0, 0, 2, 6}; /* by channel count */
    unsigned char ihdr[13];
    uLongf len_none = 0, len_up = 0;
    unsigned char *none = deflate_rows(img, 0, &len_none), *up = deflate_rows(img, 1, &len_up);
    int rc = -1;
    if (!none || !up)
        goto done;
    for (int i = 0; i < 4; i++) {
        ihdr[i] = (unsigned char)((uint32_t)img->w >> (24 - 8 * i));
        ihdr[4 + i] = (unsigned char)((uint32_t)img->h >> (24 - 8 * i));
    }
    ihdr[8] = 8; /* bit depth */
    ihdr[9] = colour_type[img->ch];
    ihdr[10] = ihdr[11] = ihdr[12] = 0; /* deflate, adaptive filtering, no interlace */
    int use_up = len_up < len_none;
    if (buf_put(out, signature, 8) || put_chunk(out, "IHDR", ihdr, 13) ||
        put_chunk(out, "IDAT", use_up ? up : none, use_up ? len_up : len_none) || put_chunk(out, "IEND", NULL, 0))
        goto done;
    rc = 0;
done:
    free(none);
    free(up);
    return rc;
}

/* Reads back what png_encode wrote (chunk CRCs, header, inflated and unfiltered rows) and
 * compares it with the pixels, so the check also guards the encoder itself. */
int png_verify(const buffer *png, const image *img)
{
    size_t stride = (size_t)img->w * img->ch, raw_len = (stride + 1) * img->h, pos = 8;
    buffer idat = {0};
    int rc = -1, seen_end = 0;
    unsigned char *raw = malloc(raw_len);
    if (!raw || png->len < 8 || memcmp(png->data, "\x89PNG\r\n\x1a\n", 8))
        goto done;
    while (pos + 12 <= png->len && !seen_end) {
        const unsigned char *p = png->data + pos;
        uint32_t len = (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
        if (pos + 12 + len > png->len)
            goto done;
        const unsigned char *q = p + 8 + len;
        uint32_t crc = (uint32_t)q[0] << 24 | (uint32_t)q[1] << 16 | (uint32_t)q[2] << 8 | q[3];
        if (crc32(0L, p + 4, len + 4) != crc)
            goto done;
        if (!memcmp(p + 4, "IHDR", 4)) {
            uint32_t w = (uint32_t)p[8] << 24 | (uint32_t)p[9] << 16 | (uint32_t)p[10] << 8 | p[11];
            uint32_t h = (uint32_t)p[12] << 24 | (uint32_t)p[13] << 16 | (uint32_t)p[14] << 8 | p[15];
            if (len != 13 || w != (uint32_t)img->w || h != (uint32_t)img->h || p[16] != 8)
                goto done;
        } else if (!memcmp(p + 4, "IDAT", 4)) {
            if (buf_put(&idat, p + 8, len))
                goto done;
        } else if (!memcmp(p + 4, "IEND", 4)) {
            seen_end = 1;
        }
        pos += 12 + len;
    }
    uLongf got = (uLongf)raw_len;
    if (!seen_end || pos != png->len || uncompress(raw, &got, idat.data, (uLong)idat.len) != Z_OK || got != raw_len)
        goto done;
    for (int y = 0; y < img->h; y++) {
        unsigned char *row = raw + (stride + 1) * y + 1;
        unsigned char filter = row[-1];
        if (filter != 0 && filter != 2)
            goto done;
        for (size_t i = 0; i < stride; i++) {
            unsigned char prev = filter == 2 && y > 0 ? img->px[stride * (y - 1) + i] : 0;
            if ((unsigned char)(row[i] + prev) != img->px[stride * y + i])
                goto done;
        }
    }
    rc = 0;
done:
    free(raw);
    free(idat.data);
    return rc;
}
