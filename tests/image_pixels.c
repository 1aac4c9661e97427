/* The shell tests' look at an image's pixels (files' bytes differ by metadata such as EXR's
 * capDate):  image_pixels same A B   exits 0 when the pixels are equal, 1 when not;
 *            image_pixels partial A  prints the count of pixels with 0 < alpha < 1. */
#include <stdio.h>
#include <string.h>

#include "nacre/image.h"

int main(int argc, char **argv)
{
    bool same = argc == 4 && !strcmp(argv[1], "same"), partial = argc == 3 && !strcmp(argv[1], "partial");
    if (!same && !partial) {
        fprintf(stderr, "usage: image_pixels same A B | image_pixels partial A\n");
        return 2;
    }
    nacre_image a = {0}, b = {0};
    nacre_error err = {0};
    if (nacre_image_read(argv[2], &a, &err) != NACRE_OK || (same && nacre_image_read(argv[3], &b, &err) != NACRE_OK)) {
        fprintf(stderr, "image_pixels: %s\n", err.message);
        nacre_image_free(&a);
        return 2;
    }
    int rc = 0;
    size_t n = (size_t)a.width * (size_t)a.height;
    if (same) {
        rc = a.width != b.width || a.height != b.height || memcmp(a.rgba, b.rgba, n * 4 * sizeof *a.rgba) != 0;
    } else {
        size_t count = 0;
        for (size_t i = 0; i < n; ++i) count += a.rgba[i * 4 + 3] > 0 && a.rgba[i * 4 + 3] < 1;
        printf("%zu\n", count);
    }
    nacre_image_free(&a);
    nacre_image_free(&b);
    return rc;
}
