/* nacre_gentex - the procedural textures of the sample materials (materials/textures/).
 *
 *   nacre_gentex DIR [NAME...]   write the PNGs (all, or the named ones) into DIR
 *   nacre_gentex --check DIR     regenerate in memory, compare byte for byte with DIR's PNGs
 *   nacre_gentex --list          print the textures this program makes
 *
 * This file has the texture list and the command line; gentex.h says how the rest is split and
 * why the output is reproducible.
 */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "gentex.h"

/* ------------------------------------------------------------------------------------------ */
/* The texture list.                                                                           */

typedef struct texture_def {
    const char *file;
    int w, h, channels;
    int (*gen)(image *img);
    const char *what;
} texture_def;

static const texture_def textures[] = {
    {"heart_membrane.png", 1024, 512, 4, gen_heart_membrane, "heart outer membrane: sRGB tissue, vessels, fat; alpha opacity"},
    {"heart_membrane_n.png", 1024, 512, 3, gen_heart_membrane_n, "heart membrane normals: vessels, fat, wrinkles, bumps"},
    {"heart_muscle.png", 512, 512, 3, gen_heart_muscle, "heart muscle: red fibres in fascicles"},
    {"heart_muscle_n.png", 256, 256, 3, gen_heart_muscle_n, "heart muscle normals"},
    {"skin_pores_n.png", 256, 256, 3, gen_skin_pores_n, "epidermis normals: pores, micro-relief"},
    {"skin_epidermis.png", 256, 256, 4, gen_skin_epidermis, "epidermis: pale, freckles; alpha opacity"},
    {"skin_dermis.png", 256, 256, 4, gen_skin_dermis, "dermis: flesh, capillaries; alpha opacity"},
    {"skin_subcutis.png", 256, 256, 3, gen_skin_subcutis, "subcutis: fat lobules and septa"},
    {"alien_scales_n.png", 256, 256, 3, gen_alien_scales_n, "alien scale normals"},
    {"alien_skin.png", 256, 256, 4, gen_alien_skin, "alien scales: greens; alpha opaque edges"},
    {"alien_spots.png", 256, 256, 4, gen_alien_spots, "alien purple spots; alpha opacity"},
    {"alien_veins.png", 256, 256, 1, gen_alien_veins, "alien vein network opacity (grey)"},
    {"alien_cells.png", 256, 256, 4, gen_alien_cells, "alien cells, membranes, nuclei; alpha opacity"},
    {"alien_core.png", 256, 256, 3, gen_alien_core, "alien marbled core"},
    {"jelly_surface_n.png", 128, 128, 3, gen_jelly_surface_n, "gentle wobble normals"},
    {"jelly_specks.png", 256, 256, 4, gen_jelly_specks, "sparse specks; alpha opacity"},
    {"jelly_bubbles.png", 256, 256, 4, gen_jelly_bubbles, "bubbles with rims and highlights; alpha opacity"},
    {"jelly_strands.png", 256, 256, 1, gen_jelly_strands, "sparse filaments opacity (grey)"},
    {"jelly_bed.png", 256, 256, 3, gen_jelly_bed, "pebble bed"},
    {"deep_bands.png", 256, 256, 4, gen_deep_bands, "agate bands; alpha opacity"},
    {"deep_dots.png", 256, 256, 1, gen_deep_dots, "dot grid opacity (grey)"},
};
enum { TEXTURE_COUNT = sizeof textures / sizeof textures[0] };

/* ------------------------------------------------------------------------------------------ */
/* Driver.                                                                                     */

static int render_texture(const texture_def *t, image *img, buffer *png)
{
    img->w = t->w;
    img->h = t->h;
    img->ch = t->channels;
    img->px = calloc((size_t)t->w * t->h, (size_t)t->channels);
    if (!img->px || t->gen(img) || png_encode(img, png))
        return -1;
    return 0;
}

static int read_file(const char *path, buffer *out)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    unsigned char chunk[65536];
    size_t n;
    int rc = 0;
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) {
        if (buf_put(out, chunk, n)) {
            rc = -1;
            break;
        }
    }
    if (ferror(f))
        rc = -1;
    fclose(f);
    return rc;
}

static int write_file(const char *path, const buffer *b)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    size_t n = fwrite(b->data, 1, b->len, f);
    return fclose(f) != 0 || n != b->len ? -1 : 0;
}

static int is_generated(const char *name)
{
    for (int i = 0; i < TEXTURE_COUNT; i++)
        if (!strcmp(textures[i].file, name))
            return 1;
    return 0;
}

/* PNGs in dir that this program does not make: a renamed texture must not leave its old file. */
static int count_strays(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0; /* every texture is then reported missing */
    int strays = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t n = strlen(e->d_name);
        if (n > 4 && !strcmp(e->d_name + n - 4, ".png") && !is_generated(e->d_name)) {
            fprintf(stderr, "%s/%s: not made by nacre_gentex (stale?)\n", dir, e->d_name);
            strays++;
        }
    }
    closedir(d);
    return strays;
}

static int wanted(const char *file, int argc, char **argv)
{
    if (argc == 0)
        return 1;
    for (int i = 0; i < argc; i++)
        if (!strcmp(argv[i], file))
            return 1;
    return 0;
}

static int run(const char *dir, int check, int argc, char **argv)
{
    int failures = 0;
    size_t total = 0;
    if (!check && mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "%s: cannot create: %s\n", dir, strerror(errno));
        return 1;
    }
    for (int i = 0; i < TEXTURE_COUNT; i++) {
        const texture_def *t = &textures[i];
        if (!wanted(t->file, argc, argv))
            continue;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, t->file);
        image img = {0};
        buffer png = {0}, disk = {0};
        if (render_texture(t, &img, &png) || png_verify(&png, &img)) {
            fprintf(stderr, "%s: generating or encoding failed\n", t->file);
            failures++;
        } else if (check) {
            if (read_file(path, &disk)) {
                fprintf(stderr, "%s: missing or unreadable\n", path);
                failures++;
            } else if (disk.len != png.len || memcmp(disk.data, png.data, png.len)) {
                fprintf(stderr, "%s: differs from the generator's output (%zu bytes on disk, %zu generated);"
                        " rebuild the regen-textures target\n", path, disk.len, png.len);
                failures++;
            }
        } else if (write_file(path, &png)) {
            fprintf(stderr, "%s: cannot write: %s\n", path, strerror(errno));
            failures++;
        }
        total += png.len;
        free(img.px);
        free(png.data);
        free(disk.data);
    }
    if (check && argc == 0)
        failures += count_strays(dir);
    if (failures)
        fprintf(stderr, "nacre_gentex: %d problem(s) in %s\n", failures, dir);
    else
        printf("nacre_gentex: %s %d textures, %zu bytes, in %s\n", check ? "checked" : "wrote",
               argc ? argc : TEXTURE_COUNT, total, dir);
    return failures ? 1 : 0;
}

static int usage(void)
{
    fprintf(stderr, "usage: nacre_gentex DIR [NAME.png...]\n"
                    "       nacre_gentex --check DIR\n"
                    "       nacre_gentex --list\n");
    return 2;
}

int main(int argc, char **argv)
{
    if (argc == 2 && !strcmp(argv[1], "--list")) {
        for (int i = 0; i < TEXTURE_COUNT; i++)
            printf("%-22s %4dx%-4d %s  %s\n", textures[i].file, textures[i].w, textures[i].h,
                   textures[i].channels == 1 ? "grey" : textures[i].channels == 3 ? "RGB " : "RGBA",
                   textures[i].what);
        return 0;
    }
    if (argc == 3 && !strcmp(argv[1], "--check"))
        return run(argv[2], 1, 0, NULL);
    if (argc >= 2 && argv[1][0] != '-') {
        for (int i = 2; i < argc; i++) {
            if (!is_generated(argv[i])) {
                fprintf(stderr, "%s: no such texture (see --list)\n", argv[i]);
                return 2;
            }
        }
        return run(argv[1], 0, argc - 2, argv + 2);
    }
    return usage();
}
