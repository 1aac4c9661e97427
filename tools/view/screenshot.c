/* Screenshots of the engine's image: the same read-back and writer as `nacre render`. */
#include <stdio.h>
#include <sys/stat.h>

#include "screenshot.h"

nacre_result view_screenshot_engine(nacre_renderer *r, const char *path, const view_look *look, nacre_error *err)
{
    nacre_image img = {0};
    nacre_result res = nacre_renderer_read_image(r, &img, err);
    if (res == NACRE_OK) view_look_image(look, path, &img);
    if (res == NACRE_OK) res = nacre_image_write(path, &img, err);
    nacre_image_free(&img);
    return res;
}

void view_screenshot_default_name(const char *name, const char *suffix, char *out, size_t len)
{
    struct stat st;
    for (int n = 1; n < 10000; ++n) {
        snprintf(out, len, "%s-%s-%d.png", name && *name ? name : "nacre", suffix, n);
        if (stat(out, &st) != 0) return;
    }
}
