/* Image checks for the viewer's shell tests (test_view.sh), through nacre_image_read and
 * nacre_image_compare (RGB, linear light):
 *   test_view_compare same A B MAX_RMSE [MAX_ABS]   same size, RMSE <= MAX_RMSE (and max |d| <= MAX_ABS)
 *   test_view_compare differ A B MIN_RMSE           same size, RMSE >= MIN_RMSE
 *   test_view_compare size A W H                    A is W x H
 *   test_view_compare varied A MIN_SPREAD           some channel spans at least MIN_SPREAD
 * Exit 0 when the check holds, 1 when it does not, 2 on bad arguments or unreadable images. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/image.h"

static int read(const char *path, nacre_image *img)
{
    nacre_error err = {0};
    if (nacre_image_read(path, img, &err) != NACRE_OK) {
        fprintf(stderr, "test_view_compare: %s\n", err.message);
        return 0;
    }
    return 1;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_view_compare same|differ|size|varied ...\n");
        return 2;
    }
    const char *mode = argv[1];
    nacre_image a = {0}, b = {0};
    int rc = 2;
    if ((!strcmp(mode, "same") || !strcmp(mode, "differ")) && argc >= 5) {
        if (!read(argv[2], &a) || !read(argv[3], &b)) goto done;
        nacre_image_diff d;
        nacre_error err = {0};
        if (nacre_image_compare(&a, &b, &d, &err) != NACRE_OK) {
            fprintf(stderr, "test_view_compare: %s vs %s: %s\n", argv[2], argv[3], err.message);
            rc = 1;
            goto done;
        }
        double tol = atof(argv[4]);
        printf("%s vs %s: rmse %.6f, max %.6f, psnr %.1f dB\n", argv[2], argv[3], d.rmse, d.max_abs, d.psnr_db);
        if (!strcmp(mode, "same")) {
            double max_abs = argc >= 6 ? atof(argv[5]) : INFINITY;
            rc = d.rmse <= tol && d.max_abs <= max_abs && !d.nonfinite_a && !d.nonfinite_b ? 0 : 1;
        } else {
            rc = d.rmse >= tol ? 0 : 1;
        }
    } else if (!strcmp(mode, "size") && argc >= 5) {
        if (!read(argv[2], &a)) goto done;
        printf("%s: %dx%d\n", argv[2], a.width, a.height);
        rc = a.width == atoi(argv[3]) && a.height == atoi(argv[4]) ? 0 : 1;
    } else if (!strcmp(mode, "varied") && argc >= 4) {
        if (!read(argv[2], &a)) goto done;
        double spread = 0;
        for (int c = 0; c < 3; ++c) {
            double lo = INFINITY, hi = -INFINITY;
            for (size_t i = 0; i < (size_t)a.width * a.height; ++i) {
                double v = a.rgba[4 * i + (size_t)c];
                lo = v < lo ? v : lo, hi = v > hi ? v : hi;
            }
            spread = hi - lo > spread ? hi - lo : spread;
        }
        printf("%s: spread %.4f\n", argv[2], spread);
        rc = spread >= atof(argv[3]) ? 0 : 1;
    } else {
        fprintf(stderr, "test_view_compare: bad arguments for \"%s\"\n", mode);
    }
done:
    nacre_image_free(&a);
    nacre_image_free(&b);
    return rc;
}
