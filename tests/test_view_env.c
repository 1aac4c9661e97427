/* The viewer's environment (tools/view/env_state.c, no window): the installed HDRIs found in a
 * folder and sorted, one loaded into the frame (SH terms and specular), a failed load keeping the
 * one before with the reason, rotation moving the SH terms, "none" taking it away, and which
 * dropped files it takes. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "env_state.h"
#include "testlib.h"

static bool write_env(const char *path, float spot_u)
{
    nacre_image img = {64, 32, calloc(64 * 32 * 4, sizeof(float))};
    if (!img.rgba) return false;
    for (int i = 0; i < 64 * 32; ++i) img.rgba[i * 4 + 3] = 1, img.rgba[i * 4] = img.rgba[i * 4 + 1] = img.rgba[i * 4 + 2] = 0.1f;
    int x = (int)(spot_u * 64);
    for (int c = 0; c < 3; ++c) img.rgba[(16 * 64 + x) * 4 + c] = 50;
    bool ok = nacre_image_write(path, &img, NULL) == NACRE_OK;
    nacre_image_free(&img);
    return ok;
}

static void test_env_state(void)
{
    char dir[] = "/tmp/nacre_view_env_XXXXXX", a[256], b[256];
    CHECK(mkdtemp(dir) != NULL);
    snprintf(a, sizeof a, "%s/b_second.exr", dir), snprintf(b, sizeof b, "%s/a_first.exr", dir);
    CHECK(write_env(a, 0.25f) && write_env(b, 0.75f));
    const char *dirs[] = {dir, NULL};
    view_env e;
    view_env_init(&e, dirs);
    CHECK(e.installed_count == 2 && !strcmp(e.installed[0], b) && !strcmp(e.installed[1], a));
    nacre_frame_desc f = {0};
    view_env_frame(&e, &f);
    CHECK(f.env_specular == NULL && f.env_sh[0][0] == 0);
    CHECK(view_env_load(&e, a) && !strcmp(e.path, a) && !e.error[0]);
    view_env_frame(&e, &f);
    CHECK(f.env_specular == &e.spec && f.env_intensity == 1 && f.env_sh[0][0] > 0);
    float before[NACRE_ENV_SH][3];
    memcpy(before, e.sh, sizeof before);
    e.rotation = 90;
    view_env_moved(&e);
    CHECK(memcmp(before, e.sh, sizeof before) != 0);
    CHECK(!view_env_load(&e, "/nonexistent/sky.exr"));
    CHECK_STR_CONTAINS(e.error, "/nonexistent/sky.exr");
    CHECK(!strcmp(e.path, a) && e.img.rgba != NULL); /* the one before stays */
    CHECK(view_env_load(&e, NULL) && !e.path[0] && e.img.rgba == NULL);
    nacre_frame_desc g = {0};
    view_env_frame(&e, &g);
    CHECK(g.env_specular == NULL);
    CHECK(view_env_is_image("x/sky.EXR") && view_env_is_image("a.hdr") && !view_env_is_image("m.json") &&
          !view_env_is_image(".exr"));
    view_env_free(&e);
    view_env_init(&e, NULL);
    printf("installed HDRIs (blender-data): %d\n", e.installed_count);
    view_env_free(&e);
    unlink(a), unlink(b), rmdir(dir);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_view_env");
    NT_RUN(test_env_state);
    return nt_finish("test_view_env");
}
