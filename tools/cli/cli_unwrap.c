/* nacre unwrap IN -o OUT: a light-map UV written into the file, by Blender (issue 21's second
 * path). The engine makes a unique light-map UV for any mesh itself (engine/mesh/uv_chart.c);
 * this writes one as TEXCOORD_1, so other tools see it too and loading skips the charting.
 * Blender's Smart UV Project charts and packs every mesh of the file into one unit square
 * (tools/unwrap/nacre_unwrap.py). The result is loaded back and kept only when nacre would use
 * its TEXCOORD_1; OUT is replaced only then (a temporary beside it, renamed). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "cli.h"
#include "nacre/mesh.h"
#include "nacre/util.h"
#include "phys/phys.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: nacre unwrap IN.gltf|IN.glb -o OUT.glb|OUT.gltf [options]\n"
            "\n"
            "Writes IN with a TEXCOORD_1 for light maps, made by Blender's Smart UV Project over all\n"
            "its meshes together (Blender is needed: apt-get install blender). OUT is a .glb, or a\n"
            ".gltf with its buffers embedded; it is replaced only when the new UV set is unique.\n"
            "\n"
            "  --angle DEG          a chart stops where the surface turns more than this (default 66)\n"
            "  --lightmap-size N    the light-map side the margins are sized for (default 512)\n"
            "  --margin-texels T    gap between charts in texels at that size (default 4)\n"
            "  --blender FILE       the Blender to run (default: $NACRE_BLENDER, else blender on PATH)\n");
}

static const char *script_path(void)
{
    const char *env = getenv("NACRE_UNWRAP_SCRIPT");
    if (env && *env) return env;
    if (access(NACRE_UNWRAP_SCRIPT_SOURCE, R_OK) == 0) return NACRE_UNWRAP_SCRIPT_SOURCE;
    return NACRE_UNWRAP_SCRIPT_INSTALLED;
}

static bool ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcasecmp(s + n - k, suffix) == 0;
}

int cli_unwrap(int argc, char **argv)
{
    const char *in = NULL, *out = NULL, *blender_arg = NULL;
    int angle = 66, size = 512, margin = 4;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        bool has = i + 1 < argc;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(a, "-o") && has) {
            out = argv[++i];
        } else if (!strcmp(a, "--blender") && has) {
            blender_arg = argv[++i];
        } else if (!strcmp(a, "--angle") && has) {
            if (!cli_parse_int(argv[++i], 1, 89, &angle))
                return cli_fail(CLI_USAGE, "unwrap: --angle takes whole degrees in [1, 89], not \"%s\"", argv[i]);
        } else if (!strcmp(a, "--lightmap-size") && has) {
            if (!cli_parse_int(argv[++i], 16, 8192, &size))
                return cli_fail(CLI_USAGE, "unwrap: --lightmap-size takes texels in [16, 8192], not \"%s\"", argv[i]);
        } else if (!strcmp(a, "--margin-texels") && has) {
            if (!cli_parse_int(argv[++i], 1, 64, &margin))
                return cli_fail(CLI_USAGE, "unwrap: --margin-texels takes texels in [1, 64], not \"%s\"", argv[i]);
        } else if (a[0] == '-' && a[1]) {
            return cli_fail(CLI_USAGE, "unwrap: unknown option or missing value: %s (try nacre unwrap --help)", a);
        } else if (in) {
            return cli_fail(CLI_USAGE, "unwrap: one input file, not \"%s\" too", a);
        } else {
            in = a;
        }
    }
    if (!in || !out) {
        usage(stderr);
        return CLI_USAGE;
    }
    if (!ends_with(in, ".gltf") && !ends_with(in, ".glb"))
        return cli_fail(CLI_USAGE, "unwrap: %s: the input is a .gltf or .glb file", in);
    if (!ends_with(out, ".gltf") && !ends_with(out, ".glb"))
        return cli_fail(CLI_USAGE, "unwrap: %s: the output is a .glb or a .gltf (buffers embedded)", out);

    /* The input as nacre reads it first: a file nacre refuses gets nacre's reason, not Blender's. */
    nacre_error err = {0};
    nacre_mesh *mesh = NULL;
    if (nacre_mesh_load(in, &mesh, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        return CLI_FAIL;
    }
    const uint32_t triangles = mesh->index_count / 3;
    nacre_mesh_destroy(mesh);

    char blender[4096], tmp[4200], msg[512];
    if (!phys_blender_find(blender_arg, blender, sizeof blender, &err)) {
        cli_error("unwrap: %s", err.message);
        return CLI_FAIL;
    }
    if (!nacre_temp_reserve(out, ends_with(out, ".glb") ? ".glb" : ".gltf", tmp, sizeof tmp, msg, sizeof msg)) {
        cli_error("unwrap: %s", msg);
        return CLI_FAIL;
    }
    /* Smart UV Project projects each chart onto a plane and never checks the result: a surface
     * that winds within the angle limit (a helix, a spiral) overlaps itself. So the result is
     * loaded back, and where nacre would not use it, made again at half the angle. */
    char v[32];
    snprintf(v, sizeof v, "%.6f", (double)margin / size);
    setenv("NACRE_UNWRAP_MARGIN", v, 1); /* the runner passes IN and OUT only: knobs by environment */
    nacre_uv_report uv1 = {0};
    double seconds = 0;
    for (;;) {
        snprintf(v, sizeof v, "%d", angle);
        setenv("NACRE_UNWRAP_ANGLE", v, 1);
        int faces = 0;
        double unused = 0, s = 0;
        if (!phys_blender_run(blender, script_path(), in, tmp, NULL, NULL, &faces, &unused, &s, &err)) {
            nacre_temp_discard(tmp);
            cli_error("unwrap: %s", err.message);
            return CLI_FAIL;
        }
        seconds += s;
        if (nacre_mesh_load(tmp, &mesh, &err) != NACRE_OK) {
            nacre_temp_discard(tmp);
            cli_error("unwrap: Blender's output does not load: %s", err.message);
            return CLI_FAIL;
        }
        uv1 = mesh->uv1_report;
        const bool used = mesh->lightmap_uv == NACRE_LIGHTMAP_UV_UV1;
        const uint32_t got = mesh->index_count / 3;
        nacre_mesh_destroy(mesh);
        if (used) break;
        if (angle <= 2) {
            nacre_temp_discard(tmp);
            cli_error("unwrap: Blender's TEXCOORD_1 would not be used even at --angle %d (%s; %.1f%% of its texels "
                      "shared, on %u of %u triangles); %s is unchanged (nacre charts the mesh itself when it loads)",
                      angle, uv1.present ? "not unique" : "missing", 100.0 * uv1.overlap, uv1.triangles, got, out);
            return CLI_FAIL;
        }
        fprintf(stderr, "nacre: unwrap: at --angle %d the charts overlap (%.1f%% of the texels shared); again at %d\n",
                angle, 100.0 * uv1.overlap, angle / 2);
        angle /= 2;
    }
    if (!nacre_temp_commit(tmp, out, msg, sizeof msg)) {
        cli_error("unwrap: %s", msg);
        return CLI_FAIL;
    }
    printf("%s: TEXCOORD_1 on %u triangles (%u read), %u islands, %.2f%% of its texels shared (angle %d); Blender "
           "%.1f s\n",
           out, uv1.triangles, triangles, uv1.islands, 100.0 * uv1.overlap, angle, seconds);
    return CLI_OK;
}
