/* The viewer's look (tools/view/look.c, no window): the shadows checkbox over the frame's lights
 * (off turns every light's off, on leaves each light its own or --shadows on's), a scene's
 * "tonemap" and "exposure" seeding it unless the command line gave them, and its screenshots'
 * pixels: a PNG tone-mapped exactly as nacre render's, an EXR left linear. */
#include <stdlib.h>
#include <string.h>

#include "look.h"
#include "testlib.h"

static nacre_frame_desc two_lights(void)
{
    nacre_frame_desc f = {0};
    f.light_count = 2;
    f.lights[0].shadows = NACRE_SHADOWS_DEFAULT, f.lights[1].shadows = NACRE_SHADOWS_OFF;
    return f;
}

static void test_shadows(void)
{
    view_look l;
    view_look_init(&l, NACRE_SHADOWS_DEFAULT);
    CHECK(l.shadows && l.tonemap == NACRE_TONEMAP_NEUTRAL && l.exposure == 0);
    nacre_frame_desc f = two_lights();
    view_look_frame(&l, &f); /* checked, nothing forced: each light its own */
    CHECK(f.lights[0].shadows == NACRE_SHADOWS_DEFAULT && f.lights[1].shadows == NACRE_SHADOWS_OFF);
    l.shadows = false; /* unchecked */
    f = two_lights();
    view_look_frame(&l, &f);
    CHECK(f.lights[0].shadows == NACRE_SHADOWS_OFF && f.lights[1].shadows == NACRE_SHADOWS_OFF);

    view_look_init(&l, NACRE_SHADOWS_ON); /* --shadows on: every light's, while checked */
    f = two_lights();
    view_look_frame(&l, &f);
    CHECK(f.lights[0].shadows == NACRE_SHADOWS_ON && f.lights[1].shadows == NACRE_SHADOWS_ON);
    l.shadows = false;
    f = two_lights();
    view_look_frame(&l, &f);
    CHECK(f.lights[0].shadows == NACRE_SHADOWS_OFF && f.lights[1].shadows == NACRE_SHADOWS_OFF);

    view_look_init(&l, NACRE_SHADOWS_OFF); /* --shadows off: the box starts unchecked */
    CHECK(!l.shadows);
    f = two_lights();
    view_look_frame(&l, &f);
    CHECK(f.lights[0].shadows == NACRE_SHADOWS_OFF);
}

static void test_seed(void)
{
    nacre_scene s;
    memset(&s, 0, sizeof s);
    s.has_tonemap = s.has_exposure = true, s.tonemap = NACRE_TONEMAP_AGX, s.exposure = -1.5f;
    view_look l;
    view_look_init(&l, NACRE_SHADOWS_DEFAULT);
    view_look_seed_scene(&l, &s);
    CHECK(l.tonemap == NACRE_TONEMAP_AGX && l.exposure == -1.5f);
    view_look_init(&l, NACRE_SHADOWS_DEFAULT); /* given on the command line: kept */
    l.tonemap = NACRE_TONEMAP_NONE, l.tonemap_set = true, l.exposure = 2, l.exposure_set = true;
    view_look_seed_scene(&l, &s);
    CHECK(l.tonemap == NACRE_TONEMAP_NONE && l.exposure == 2);
    s.has_tonemap = s.has_exposure = false; /* a scene without the keys: the defaults stay */
    view_look_init(&l, NACRE_SHADOWS_DEFAULT);
    view_look_seed_scene(&l, &s);
    CHECK(l.tonemap == NACRE_TONEMAP_NEUTRAL && l.exposure == 0);
}

static void test_image(void)
{
    enum { N = 8 };
    float px[N * 4];
    for (int i = 0; i < N * 4; ++i) px[i] = (i % 4 == 3) ? (i / 4 == 5 ? 0.5f : 1.0f) : 0.3f * (float)(i / 4) + 0.01f * (float)(i % 4);
    nacre_image a = {N, 1, malloc(sizeof px)}, b = {N, 1, malloc(sizeof px)}, c = {N, 1, malloc(sizeof px)};
    CHECK(a.rgba && b.rgba && c.rgba);
    memcpy(a.rgba, px, sizeof px), memcpy(b.rgba, px, sizeof px), memcpy(c.rgba, px, sizeof px);
    view_look l;
    view_look_init(&l, NACRE_SHADOWS_DEFAULT);
    l.tonemap = NACRE_TONEMAP_ACES, l.exposure = 1.25f;
    view_look_image(&l, "/tmp/shot.png", &a);
    nacre_image_tonemap(&b, NACRE_TONEMAP_ACES, 1.25);
    CHECK(memcmp(a.rgba, b.rgba, sizeof px) == 0);   /* nacre render's PNG, to the bit */
    CHECK(memcmp(a.rgba, px, sizeof px) != 0);       /* and not the linear image */
    view_look_image(&l, "/tmp/shot.EXR", &c);
    CHECK(memcmp(c.rgba, px, sizeof px) == 0);       /* EXR: scene-referred, untouched */
    nacre_image_free(&a), nacre_image_free(&b), nacre_image_free(&c);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_view_look");
    NT_RUN(test_shadows);
    NT_RUN(test_seed);
    NT_RUN(test_image);
    return nt_finish("test_view_look");
}
