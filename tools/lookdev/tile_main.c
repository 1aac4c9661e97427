/* nacre-tile: linear images (nacre render's and nacre phys's EXRs) side by side in one PNG,
 * tone-mapped as nacre render's PNGs are (tools/lookdev/pictures.sh, docs/lookdev.md). With
 * --env, each image's transparent pixels get the environment behind them as `nacre render
 * --background env` puts it (nacre_image_background, the camera of --mesh and --view), so a
 * Cycles image rendered on a transparent film is shown against the same sky as nacre's. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/nacre.h"
#include "tile.h"

static int usage(FILE *f, int rc)
{
    fprintf(f, "usage: nacre-tile -o OUT.png [--columns N] [--gap PX] [--tonemap none|neutral|aces|agx]\n"
               "                  [--exposure EV] [--env FILE [--env-intensity X] [--env-rotation DEG]\n"
               "                  --mesh NAME|FILE [--view YAW,PITCH[,DIST]]] IMAGE...\n"
               "Puts the images in rows of N (default: all in one row), each centred in a cell of the largest\n"
               "size, PX pixels apart (default 4) over mid grey, then tone-maps the whole (default neutral,\n"
               "as nacre render's PNGs) and writes it atomically. An .exr output stays linear. --env puts\n"
               "that environment behind each image's transparent pixels as nacre render --background env\n"
               "does, seen by the camera nacre render uses for --mesh at --view (default 0,15).\n");
    return rc;
}

static bool number(const char *s, double lo, double hi, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end || !(v >= lo && v <= hi)) return false;
    *out = v;
    return true;
}

int main(int argc, char **argv)
{
    const char *out_path = NULL, *env_path = NULL, *mesh_name = NULL;
    double columns = 0, gap = 4, ev = 0, env_intensity = 1, env_rotation = 0;
    float view[3] = {0, 15, 0};
    nacre_tonemap op = NACRE_TONEMAP_NEUTRAL;
    int first = argc;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) return usage(stdout, 0);
        if (a[0] != '-') {
            first = i;
            break;
        }
        if (i + 1 >= argc) return fprintf(stderr, "nacre-tile: %s needs a value\n", a), 2;
        const char *v = argv[++i];
        bool ok = true;
        if (!strcmp(a, "-o")) out_path = v;
        else if (!strcmp(a, "--columns")) ok = number(v, 1, 256, &columns);
        else if (!strcmp(a, "--gap")) ok = number(v, 0, 256, &gap);
        else if (!strcmp(a, "--exposure")) ok = number(v, -20, 20, &ev);
        else if (!strcmp(a, "--tonemap")) ok = nacre_tonemap_from_name(v, &op);
        else if (!strcmp(a, "--env")) env_path = v;
        else if (!strcmp(a, "--env-intensity")) ok = number(v, 0, 1e6, &env_intensity);
        else if (!strcmp(a, "--env-rotation")) ok = number(v, -36000, 36000, &env_rotation);
        else if (!strcmp(a, "--mesh")) mesh_name = v;
        else if (!strcmp(a, "--view")) {
            char extra;
            view[2] = 0;
            ok = sscanf(v, "%f,%f,%f%c", &view[0], &view[1], &view[2], &extra) >= 2 && view[2] >= 0;
        }
        else return fprintf(stderr, "nacre-tile: unknown option \"%s\"\n", a), usage(stderr, 2);
        if (!ok) return fprintf(stderr, "nacre-tile: %s: bad value \"%s\"\n", a, v), 2;
    }
    int n = argc - first;
    if (!out_path || n < 1) return fprintf(stderr, "nacre-tile: needs -o OUT and at least one image\n"), usage(stderr, 2);
    if (!env_path != !mesh_name) return fprintf(stderr, "nacre-tile: --env and --mesh go together\n"), 2;
    nacre_image *in = calloc((size_t)n, sizeof *in), tiled = {0}, env = {0};
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    int rc = 1;
    if (!in) return fprintf(stderr, "nacre-tile: out of memory\n"), 1;
    if (env_path && (nacre_image_read(env_path, &env, &err) != NACRE_OK ||
                     (nacre_mesh_is_builtin(mesh_name) ? nacre_mesh_create_builtin(mesh_name, &mesh, &err)
                                                       : nacre_mesh_load(mesh_name, &mesh, &err)) != NACRE_OK)) {
        fprintf(stderr, "nacre-tile: %s\n", err.message);
        goto done;
    }
    for (int i = 0; i < n; ++i) {
        if (nacre_image_read(argv[first + i], &in[i], &err) != NACRE_OK) {
            fprintf(stderr, "nacre-tile: %s\n", err.message);
            goto done;
        }
        if (mesh && lookdev_env_behind(&in[i], &env, (float)env_intensity, (float)env_rotation, mesh, view, &err) != NACRE_OK) {
            fprintf(stderr, "nacre-tile: %s: %s\n", argv[first + i], err.message);
            goto done;
        }
    }
    const float grey[3] = {0.214f, 0.214f, 0.214f}; /* sRGB 0.5 */
    if (lookdev_tile(in, n, columns > 0 ? (int)columns : n, (int)gap, grey, &tiled, &err) != NACRE_OK) {
        fprintf(stderr, "nacre-tile: %s\n", err.message);
        goto done;
    }
    size_t len = strlen(out_path);
    bool exr = len > 4 && !strcmp(out_path + len - 4, ".exr");
    if (!exr) nacre_image_tonemap(&tiled, op, ev);
    if (nacre_image_write(out_path, &tiled, &err) != NACRE_OK) {
        fprintf(stderr, "nacre-tile: %s\n", err.message);
        goto done;
    }
    printf("wrote %s (%dx%d, %d images)\n", out_path, tiled.width, tiled.height, n);
    rc = 0;
done:
    for (int i = 0; i < n; ++i) nacre_image_free(&in[i]);
    nacre_image_free(&tiled);
    nacre_image_free(&env);
    nacre_mesh_destroy(mesh);
    free(in);
    return rc;
}
