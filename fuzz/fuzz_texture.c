/* libFuzzer target: texture loading as the renderer does it (nacre_io_image_info, then the 8-bit
 * load with and without a resize) and as nacre_image_read does it (float). The file extension
 * follows the input's magic bytes, as a user's file would be named; unknown content gets ".png",
 * the most common texture type, which also makes OpenImageIO try its other readers. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_tempfile.h"
#include "io.h"
#include "nacre/image.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char *extension_for(const uint8_t *d, size_t n)
{
    static const struct {
        const char *magic;
        size_t len;
        const char *ext;
    } table[] = {
        {"\x89PNG", 4, ".png"}, {"\xff\xd8\xff", 3, ".jpg"}, {"v/1\x01", 4, ".exr"},
        {"II*\0", 4, ".tif"},   {"MM\0*", 4, ".tif"},        {"BM", 2, ".bmp"},
        {"#?", 2, ".hdr"},      {"P", 1, ".pnm"},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (n >= table[i].len && memcmp(d, table[i].magic, table[i].len) == 0) return table[i].ext;
    return ".png";
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_write_temp(data, size, extension_for(data, size));
    if (!path) return 0;
    char msg[1024];
    int w = 0, h = 0, c = 0;
    if (nacre_io_image_info(path, &w, &h, &c, msg, sizeof msg) != 0) return 0;
    /* Decoding is bounded by the header check (16384 a side, 2^28 pixels); keep each run quick. */
    if ((long long)w * h > (1LL << 20)) return 0;
    uint8_t *px = NULL;
    int ow = 0, oh = 0;
    if (nacre_io_image_load_rgba8(path, 0, 0, &px, &ow, &oh, msg, sizeof msg) == 0) free(px);
    px = NULL;
    if (nacre_io_image_load_rgba8(path, 16, 8, &px, &ow, &oh, msg, sizeof msg) == 0) free(px);
    nacre_image img;
    nacre_error err = {0};
    if (nacre_image_read(path, &img, &err) == NACRE_OK) nacre_image_free(&img);
    return 0;
}
