/* The viewer's edits reach the renderer without reloads (tools/view/apply.c, no window): a
 * slider-type edit of the document (a layer's depth, a tint) goes through set_material on the
 * same renderer and opens no texture file (its maps garbled on disk meanwhile); a texture saved on disk, seen by the document's file
 * watch, is read again, alone; hiding a layer reads nothing; a new mesh or size makes a new
 * renderer, which may start as a normal-taps preview. heart.json and its textures are copied into the test's scratch directory. Also
 * prints the time of a slider edit (the material copy the panel's edit is checked through, and
 * set_material). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <time.h>

#include "apply.h"
#include "nacre/util.h"
#include "render_util.h"
#include "testlib.h"

#define SIZE 64

/* heart.json with its four maps in a directory of the test's own; returns the material's path. */
static const char *private_heart(char *buf, size_t len)
{
    char dir[2048], tex[2100], from[2300], to[2300];
    rt_scratch(dir, sizeof dir, "view_apply");
    mkdir(dir, 0755);
    snprintf(tex, sizeof tex, "%s/textures", dir);
    mkdir(tex, 0755);
    const char *maps[4] = {"heart_membrane.png", "heart_membrane_n.png", "heart_muscle.png", "heart_muscle_n.png"};
    for (int i = 0; i < 4; ++i) {
        snprintf(from, sizeof from, "%s", nt_src("materials/textures"));
        snprintf(from + strlen(from), sizeof from - strlen(from), "/%s", maps[i]);
        snprintf(to, sizeof to, "%s/%s", tex, maps[i]);
        CHECK_MSG(rt_copy_file(from, to), "copy %s", from);
    }
    snprintf(buf, len, "%s/heart.json", dir);
    CHECK(rt_copy_file(nt_src("materials/heart.json"), buf));
    return buf;
}

/* A file overwritten in place by zeros of its own size, its mtime put back: what the renderer's
 * unchanged-file test (path, size, mtime, inode) still takes for the same file, while opening it
 * as an image fails. `restore` writes the bytes back, with the same mtime. */
typedef struct garbled {
    char path[2600];
    char *bytes;
    size_t size;
    struct timespec times[2];
} garbled;

static bool put_back_times(const garbled *g) { return utimensat(AT_FDCWD, g->path, g->times, 0) == 0; }

static bool garble(garbled *g, const char *dir, const char *name)
{
    snprintf(g->path, sizeof g->path, "%s/textures/%s", dir, name);
    struct stat st;
    FILE *f = fopen(g->path, "rb");
    if (!f) return false;
    if (stat(g->path, &st) != 0) {
        fclose(f);
        return false;
    }
    g->size = (size_t)st.st_size;
    g->times[0] = st.st_atim, g->times[1] = st.st_mtim;
    g->bytes = malloc(g->size);
    bool ok = g->bytes && fread(g->bytes, 1, g->size, f) == g->size;
    fclose(f);
    char *zeros = calloc(1, g->size);
    f = ok && zeros ? fopen(g->path, "r+b") : NULL; /* in place: the same inode */
    ok = f && fwrite(zeros, 1, g->size, f) == g->size;
    if (f) ok = (fclose(f) == 0) && ok;
    free(zeros);
    return ok && put_back_times(g);
}

static bool restore(garbled *g)
{
    FILE *f = fopen(g->path, "r+b");
    bool ok = f && fwrite(g->bytes, 1, g->size, f) == g->size;
    if (f) ok = (fclose(f) == 0) && ok;
    free(g->bytes);
    g->bytes = NULL;
    return ok && put_back_times(g);
}

static bool draw(nacre_renderer *r, nacre_image *out)
{
    nacre_error err = {0};
    nacre_image_free(out);
    /* As the viewer does: frames until the staged light maps are complete (VIEW_LIGHTMAP_STEPS). */
    bool ok = true;
    int frames = 0;
    do ok = nacre_renderer_render(r, NULL, &err) == NACRE_OK;
    while (ok && nacre_renderer_refining(r, NULL, NULL) && ++frames < 100);
    ok = ok && !nacre_renderer_refining(r, NULL, NULL) && nacre_renderer_read_image(r, out, &err) == NACRE_OK;
    CHECK_MSG(ok, "frame: %s", err.message);
    return ok;
}

static void muscle_red(double u, double v, const void *user, float rgba[4])
{
    (void)user;
    rgba[0] = 0.9f, rgba[1] = (float)(0.2 * u), rgba[2] = (float)(0.1 * v), rgba[3] = 1;
}

static void test_edits(nacre_context *ctx)
{
    char path[2400];
    private_heart(path, sizeof path);
    view_doc d;
    view_doc_init(&d, path);
    CHECK(view_doc_load(&d, false) && view_doc_set_mesh(&d, "heart"));
    nacre_renderer *r = NULL;
    bool replaced = false;
    nacre_image img = {0}, before = {0};
    if (!view_apply(ctx, &r, &d, SIZE, SIZE, &replaced) || !draw(r, &img)) {
        fprintf(stderr, "first renderer: %s\n", d.file_error);
        CHECK(false);
        view_doc_free(&d);
        return;
    }
    CHECK(replaced);
    const nacre_stats *s = nacre_renderer_stats(r);
    uint32_t reads = s->texture_reads;
    CHECK_MSG(reads == 4, "heart.json has 4 maps: %u reads", reads);

    /* A slider: depth and tint, as panel.c edits them. Its maps were opened when the edit last
     * went through the file format; now they are garbled in place with their size and mtime
     * kept, so an edit that opened any of them again would fail. */
    garbled g[4];
    const char *maps[4] = {"heart_membrane.png", "heart_membrane_n.png", "heart_muscle.png", "heart_muscle_n.png"};
    for (int i = 0; i < 4; ++i) CHECK(garble(&g[i], d.dir, maps[i]));
    nacre_renderer *same = r;
    d.edit->layers[1].depth_m *= 1.5f;
    d.edit->layers[0].tint[2] = 0.4f;
    view_doc_material_changed(&d);
    before = img, img = (nacre_image){0};
    double t0 = nacre_now_ms();
    CHECK(view_apply(ctx, &r, &d, SIZE, SIZE, &replaced));
    double slider_ms = nacre_now_ms() - t0;
    CHECK_MSG(!replaced && r == same, "a slider edit made a new renderer");
    CHECK_MSG(s->texture_reads == reads, "a slider edit read %u texture files", s->texture_reads - reads);
    if (draw(r, &img)) CHECK_MSG(rt_max_diff(&before, &img) > 0.01, "the slider edit is not on screen");
    printf("heart %dx%d: a slider edit applied in %.2f ms (no texture read)\n", SIZE, SIZE, slider_ms);
    for (int i = 0; i < 4; ++i) CHECK(restore(&g[i]));

    /* Hiding a layer (display only): its opacity becomes a constant, still no file read. */
    d.hidden[0] = true;
    view_doc_display_changed(&d);
    CHECK(view_apply(ctx, &r, &d, SIZE, SIZE, &replaced) && !replaced);
    CHECK(s->texture_reads == reads);
    d.hidden[0] = false;
    view_doc_display_changed(&d);
    CHECK(view_apply(ctx, &r, &d, SIZE, SIZE, &replaced) && !replaced);
    CHECK(s->texture_reads == reads);

    /* The muscle's base map saved on disk: the watch sees it, that file alone is read again. */
    char muscle[2500];
    snprintf(muscle, sizeof muscle, "%s/textures/heart_muscle.png", d.dir);
    CHECK(rt_write_texture(muscle, 512, 512, false, muscle_red, NULL));
    CHECK_MSG(view_doc_poll(&d, true), "the document's watch missed the saved texture");
    nacre_image_free(&before);
    before = img, img = (nacre_image){0};
    CHECK(view_apply(ctx, &r, &d, SIZE, SIZE, &replaced) && !replaced);
    CHECK_MSG(s->texture_reads == reads + 1, "a saved texture: %u reads, wanted 1", s->texture_reads - reads);
    if (draw(r, &img)) CHECK_MSG(rt_max_diff(&before, &img) > 0.01, "the saved texture is not on screen");

    /* A new mesh, a new size: new renderers. */
    CHECK(view_doc_set_mesh(&d, "sphere"));
    CHECK(view_apply(ctx, &r, &d, SIZE, SIZE, &replaced) && replaced);
    CHECK(view_apply(ctx, &r, &d, SIZE, SIZE, &replaced) && !replaced);
    CHECK(view_apply(ctx, &r, &d, SIZE + 16, SIZE, &replaced) && replaced);

    /* The viewer's first picture: a new renderer starts in normal-taps, no light maps computed;
     * the next apply takes the light maps in place on the same renderer. */
    bool previewed = false;
    CHECK(view_apply_preview(ctx, &r, &d, SIZE, SIZE + 16, &replaced, &previewed) && replaced && previewed);
    s = nacre_renderer_stats(r);
    if (draw(r, &img))
        CHECK_MSG(!strcmp(s->lighting, "normal-taps") && s->lightmap_updates == 0 && rt_inspect(&img).covered > 0,
                  "preview: %s, %u light-map updates", s->lighting, s->lightmap_updates);
    same = r;
    CHECK(view_apply(ctx, &r, &d, SIZE, SIZE + 16, &replaced) && !replaced && r == same);
    if (draw(r, &img)) CHECK_MSG(!strcmp(s->lighting, "lightmap") && s->lightmap_updates == 1, "refined: %s, %u updates",
                                 s->lighting, s->lightmap_updates);
    /* An edit in place is not previewed. */
    CHECK(view_apply_preview(ctx, &r, &d, SIZE, SIZE + 16, &replaced, &previewed) && !replaced && !previewed);

    nacre_image_free(&img);
    nacre_image_free(&before);
    nacre_renderer_destroy(r);
    view_doc_free(&d);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "view_apply");
    (void)argc;
    nacre_context *ctx = rt_context_create();
    NT_RUN_WITH(test_edits, ctx);
    rt_context_finish(ctx);
    return nt_finish("view_apply");
}
