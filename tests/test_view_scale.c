/* The viewer's adaptive render scale and its cache folder (tools/view/responsive.c), without a
 * window: full resolution when idle; while interacting the largest step whose estimated frame
 * fits the budget, from frames timed at any scale; the floor; a slow frame lowering the scale at
 * once and aging out. */
#include <stdlib.h>
#include <string.h>

#include "responsive.h"
#include "testlib.h"

/* A history of n frames of ms at scale sc, then the next scale. */
static float after(float ms, float sc, int n, bool interacting)
{
    view_scale s = {0};
    for (int i = 0; i < n; ++i) view_scale_note(&s, ms, sc);
    return view_scale_next(&s, interacting, 50);
}

static void test_scale_choice(void)
{
    CHECK(after(800, 1, 4, false) == 1.0f);   /* idle: every pixel, however slow */
    CHECK(after(800, 1, 0, true) == 1.0f);    /* nothing timed yet */
    CHECK(after(30, 1, 4, true) == 1.0f);     /* within the budget already */
    CHECK(after(200, 1, 4, true) == 0.5f);    /* sqrt(50 / 200) */
    CHECK(after(50, 0.5f, 4, true) == 0.5f);  /* timed at 0.5: the same estimate, a steady choice */
    CHECK(after(100, 1, 4, true) == 0.625f);  /* sqrt(0.5) = 0.707, down to a step */
    CHECK(after(800, 1, 4, true) == 0.25f);   /* sqrt(1/16) */
    CHECK(after(5000, 1, 4, true) == VIEW_SCALE_MIN); /* the floor */
    /* One slow frame among fast ones lowers the scale at once, and ages out after the history. */
    view_scale s = {0};
    for (int i = 0; i < 3; ++i) view_scale_note(&s, 20, 1);
    view_scale_note(&s, 800, 1);
    CHECK(view_scale_next(&s, true, 50) == 0.25f && s.current == 0.25f);
    for (int i = 0; i < VIEW_SCALE_HISTORY - 1; ++i) view_scale_note(&s, 3, 0.25f);
    CHECK(view_scale_next(&s, true, 50) == 0.25f); /* still in the history */
    view_scale_note(&s, 3, 0.25f);
    CHECK(view_scale_next(&s, true, 50) == 1.0f); /* 3 / 0.0625 = 48 ms at full size */
    /* Bad samples are not taken. */
    view_scale_note(&s, -1, 1), view_scale_note(&s, 10, 0);
    CHECK(s.count == VIEW_SCALE_HISTORY && view_scale_next(&s, true, 50) == 1.0f);
}

static void test_cache_dir(void)
{
    char buf[256];
    CHECK(!strcmp(view_cache_dir("/tmp/x", buf, sizeof buf), "/tmp/x"));
    CHECK(view_cache_dir("", buf, sizeof buf) == NULL); /* --pipeline-cache off */
    setenv("XDG_CACHE_HOME", "/xdg", 1);
    setenv("HOME", "/home/u", 1);
    CHECK(!strcmp(view_cache_dir(NULL, buf, sizeof buf), "/xdg/nacre"));
    unsetenv("XDG_CACHE_HOME");
    CHECK(!strcmp(view_cache_dir(NULL, buf, sizeof buf), "/home/u/.cache/nacre"));
    unsetenv("HOME");
    CHECK(view_cache_dir(NULL, buf, sizeof buf) == NULL);
    CHECK(view_cache_dir("/a/path/too/long/for/the/buffer", buf, 8) == NULL);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_view_scale");
    NT_RUN(test_scale_choice);
    NT_RUN(test_cache_dir);
    return nt_finish("test_view_scale");
}
