/* nacre view MATERIAL: the interactive viewer (tools/view/). This file is its command line. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "view/view.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: nacre view MATERIAL [options]\n"
            "\n"
            "A window on MATERIAL drawn with the passes of nacre render, a panel to tune it, and live\n"
            "reload: saving the file or any texture it uses updates the view within a second. A file\n"
            "with errors keeps the last good material on screen and shows FILE:LINE:COL.\n"
            "\n"
            "  --mesh NAME|FILE        sphere, plane, cube, heart (default) or a .gltf/.glb file\n"
            "                          (also by dropping a file on the window)\n"
            "  --size WxH              window size (default 1280x800); the render follows the window\n"
            "  --view YAW,PITCH[,DIST] initial camera, as nacre render (default 0,15, distance fit)\n"
            "  --light YAW,PITCH       initial light, as nacre render (default 35,40)\n"
            "  --beat on|off           the heart beat (default: on for heart.json on the heart mesh)\n"
            "  --render-scale 1|2|4    render at 1/N of the window size (default 1; 2 on CPU devices\n"
            "                          such as lavapipe, unless --frames is given)\n"
            "  --frames N              scripted: render every frame, exit after N frames\n"
            "  --screenshot FILE       where screenshots of the engine's image go (exactly what nacre\n"
            "                          render writes); with --frames, written on exit\n"
            "  --window-screenshot FILE  the whole window, panel included; with --frames, on exit\n"
            "  --save-as FILE          on exit, write the material as edited (atomically)\n"
            "  --no-panel              start with the panel hidden\n"
            "  --device SUBSTRING      pick the Vulkan device by name (also NACRE_DEVICE)\n"
            "  --validate              Khronos validation; any error makes the exit status 1\n"
            "  --verbose               print validation warnings too\n"
            "\n"
            "controls:\n"
            "  left drag               orbit            Shift + left drag   move the light\n"
            "  right/middle drag       pan              Ctrl + left drag    pan\n"
            "  wheel                   zoom             R                   reset view and light\n"
            "  B                       heart beat       M                   next built-in mesh\n"
            "  L                       next light map   1..9 / 0            solo a layer / none\n"
            "  P, F12                  screenshot       Shift+P, Shift+F12  window screenshot\n"
            "  Tab, F1                 panel            F5                  reload now\n"
            "  Esc, Q                  quit\n"
            "\n"
            "Signals: SIGUSR1 takes a screenshot (like P), SIGINT/SIGTERM quit cleanly. Progress lines\n"
            "(\"nacre view: ready ...\", \"reloaded FILE\", \"screenshot FILE\") go to stdout, errors\n"
            "to stderr.\n");
}

static int parse(int argc, char **argv, view_opts *o)
{
    *o = (view_opts){.mesh = "heart", .width = 1280, .height = 800, .beat = -1, .view = {0, 15, 0}, .view_n = 2,
                     .light = {35, 40}};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        }
        bool flag = !strcmp(a, "--validate") || !strcmp(a, "--verbose") || !strcmp(a, "--no-panel");
        if (a[0] == '-' && a[1] && !flag && i + 1 >= argc) {
            cli_error("view: %s needs a value", a);
            return CLI_USAGE;
        }
        const char *v = flag ? NULL : argv[i + 1];
        if (!strcmp(a, "--mesh")) o->mesh = v, ++i;
        else if (!strcmp(a, "--size")) {
            if (!cli_parse_size(v, &o->width, &o->height)) {
                cli_error("view: --size wants WxH with each side 1..16384, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--view")) {
            o->view_n = cli_parse_floats(v, o->view, 3);
            if (o->view_n < 2 || (o->view_n == 3 && !(o->view[2] > 0))) {
                cli_error("view: --view wants YAW,PITCH[,DISTANCE] in degrees and metres (distance > 0), got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--light")) {
            if (cli_parse_floats(v, o->light, 2) != 2) {
                cli_error("view: --light wants YAW,PITCH in degrees, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--beat")) {
            if (!strcmp(v, "on")) o->beat = 1;
            else if (!strcmp(v, "off")) o->beat = 0;
            else {
                cli_error("view: --beat wants on or off, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--render-scale")) {
            if (!cli_parse_int(v, 1, 4, &o->render_scale) || o->render_scale == 3) {
                cli_error("view: --render-scale wants 1, 2 or 4, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--frames")) {
            if (!cli_parse_int(v, 1, 100000000, &o->frames)) {
                cli_error("view: --frames wants a count from 1 to 100000000, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--screenshot")) o->screenshot = v, ++i;
        else if (!strcmp(a, "--window-screenshot")) o->window_shot = v, ++i;
        else if (!strcmp(a, "--save-as")) o->save_as = v, ++i;
        else if (!strcmp(a, "--device")) o->device = v, ++i;
        else if (!strcmp(a, "--validate")) o->validate = true;
        else if (!strcmp(a, "--verbose")) o->verbose = true;
        else if (!strcmp(a, "--no-panel")) o->no_panel = true;
        else if (a[0] == '-' && a[1]) {
            cli_error("view: unknown option \"%s\" (try nacre view --help)", a);
            return CLI_USAGE;
        } else if (o->material) {
            cli_error("view: one material at a time (got \"%s\" and \"%s\")", o->material, a);
            return CLI_USAGE;
        } else o->material = a;
    }
    if (!o->material) {
        usage(stderr);
        return CLI_USAGE;
    }
    return CLI_OK;
}

static bool png_or_exr(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash)) return false;
    return !strcmp(dot, ".png") || !strcmp(dot, ".PNG") || !strcmp(dot, ".exr") || !strcmp(dot, ".EXR");
}

int cli_view(int argc, char **argv)
{
    view_opts o;
    int rc = parse(argc, argv, &o);
    if (rc != CLI_OK) return rc < 0 ? CLI_OK : rc;
    const char *shots[2] = {o.screenshot, o.window_shot};
    for (int i = 0; i < 2; ++i)
        if (shots[i] && !png_or_exr(shots[i])) {
            cli_error("view: screenshot \"%s\" must end in .png or .exr", shots[i]);
            return CLI_USAGE;
        }
    return view_run(&o);
}
