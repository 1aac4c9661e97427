/* nacre view MATERIAL|SCENE: the interactive viewer (tools/view/). This file is its command line. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "nacre/scene.h"
#include "view/viewer.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: nacre view MATERIAL [options]\n"
            "       nacre view SCENE.json [options]\n"
            "\n"
            "A window on MATERIAL drawn with the passes of nacre render, a panel to tune it, and live\n"
            "reload: saving the file or any texture it uses updates the view within a second. A file\n"
            "with errors keeps the last good material on screen and shows FILE:LINE:COL.\n"
            "On a scene file (docs/scenes.md) the panel lists its objects: pick one there or click\n"
            "it in the view to edit its material; any file of the scene (the scene, its meshes,\n"
            "materials and textures) reloads live. --mesh and --beat do not apply to a scene.\n"
            "\n"
            "  --mesh NAME|FILE        sphere, plane, cube, heart (default) or a .gltf/.glb file\n"
            "                          (also by dropping a file on the window)\n"
            "  --size WxH              window size (default 1280x800); the render follows the window\n"
            "  --view YAW,PITCH[,DIST] initial camera, as nacre render (default 0,15, distance fit)\n"
            "  --light YAW,PITCH       initial light, as nacre render (default 35,40)\n"
            "  --beat on|off           the heart beat (default: on for heart.json on the heart mesh)\n"
            "  --render-scale 1|2|4    render at 1/N of the window size (default 1; 2 on CPU devices\n"
            "                          such as lavapipe, unless --frames is given)\n"
            "  --adaptive on|off       while the view is dragged, draw fewer pixels to keep each frame\n"
            "                          near 100 ms, the full picture once it stops (default on)\n"
            "  --env FILE              environment light, as nacre render's (with --env-intensity X,\n"
            "                          --env-rotation DEG; a scene's own environment otherwise)\n"
            "  --tonemap OP            none | neutral | aces | agx: the window's and the PNG\n"
            "                          screenshots' display transform, as nacre render's (default: a\n"
            "                          scene's \"tonemap\", else neutral; the panel's Look section)\n"
            "  --exposure EV           scales the light by 2^EV before the tone map (default 0)\n"
            "  --shadows on|off        every light's shadow maps (default: each light's own; the\n"
            "                          panel's shadows checkbox)\n"
            "  --aa 1|4|9|16           samples per pixel, supersampled (default 4 on GPUs; 1 on CPU\n"
            "                          devices, which render at half size, and with --frames, so\n"
            "                          screenshots match nacre render's default)\n"
            "  --frames N              scripted: render every frame, exit after N frames\n"
            "  --screenshot FILE       where screenshots of the engine's image go (exactly what nacre\n"
            "                          render writes); with --frames, written on exit\n"
            "  --window-screenshot FILE  the whole window, panel included; with --frames, on exit\n"
            "  --save-as FILE          on exit, write the material as edited (atomically)\n"
            "  --no-panel              start with the panel hidden\n"
            "  --trace                 on exit, print the frame times: median, longest, and every\n"
            "                          frame over 0.5 s with what it did\n"
            "  --orbit N               scripted: once the picture is complete, N frames of a camera\n"
            "                          drag (2 degrees a frame), as a user's: fewer pixels while it\n"
            "                          lasts (the adaptive render scale), the full picture after\n"
            "  --pipeline-cache DIR|off  the compiled pipelines kept for the next run (default\n"
            "                          $XDG_CACHE_HOME/nacre, else ~/.cache/nacre)\n"
            "  --pick X,Y              scripted: click at window pixel X,Y once the first frame is\n"
            "                          up (a scene: picks the object there)\n"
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
            "  Space                   play / pause a mesh file's animation (the panel scrubs it)\n"
            "  Esc, Q                  quit\n"
            "\n"
            "Signals: SIGUSR1 takes a screenshot (like P), SIGINT/SIGTERM quit cleanly. Progress lines\n"
            "(\"nacre view: ready ...\", \"reloaded FILE\", \"screenshot FILE\") go to stdout, errors\n"
            "to stderr.\n");
}

static int parse(int argc, char **argv, view_opts *o, cli_env *env)
{
    *o = (view_opts){.beat = -1};
    cli_scene sc = cli_scene_defaults(1280, 800);
    cli_look look = {0};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        }
        int taken = cli_scene_option("view", argc, argv, &i, false, &sc);
        if (!taken) taken = cli_env_option("view", argc, argv, &i, env);
        if (!taken) taken = cli_shadows_option("view", argc, argv, &i, &sc);
        if (!taken) taken = cli_look_option("view", argc, argv, &i, &look);
        if (taken == CLI_USAGE) return CLI_USAGE;
        if (taken) continue;
        bool flag = !strcmp(a, "--validate") || !strcmp(a, "--verbose") || !strcmp(a, "--no-panel") ||
                    !strcmp(a, "--trace");
        if (a[0] == '-' && a[1] && !flag && i + 1 >= argc) return cli_fail(CLI_USAGE, "view: %s needs a value", a);
        const char *v = flag ? NULL : argv[i + 1];
        if (!strcmp(a, "--beat")) {
            if (!strcmp(v, "on")) o->beat = 1;
            else if (!strcmp(v, "off")) o->beat = 0;
            else {
                return cli_fail(CLI_USAGE, "view: --beat wants on or off, got \"%s\"", v);
            }
            ++i;
        } else if (!strcmp(a, "--render-scale")) {
            if (!cli_parse_int(v, 1, 4, &o->render_scale) || o->render_scale == 3) {
                return cli_fail(CLI_USAGE, "view: --render-scale wants 1, 2 or 4, got \"%s\"", v);
            }
            ++i;
        } else if (!strcmp(a, "--aa")) {
            if (!cli_parse_int(v, 1, 16, &o->samples) || (o->samples != 1 && o->samples != 4 && o->samples != 9 &&
                                                          o->samples != 16)) {
                return cli_fail(CLI_USAGE, "view: --aa wants 1, 4, 9 or 16 samples per pixel, got \"%s\"", v);
            }
            ++i;
        } else if (!strcmp(a, "--frames")) {
            if (!cli_parse_int(v, 1, 100000000, &o->frames)) {
                return cli_fail(CLI_USAGE, "view: --frames wants a count from 1 to 100000000, got \"%s\"", v);
            }
            ++i;
        } else if (!strcmp(a, "--screenshot")) o->screenshot = v, ++i;
        else if (!strcmp(a, "--window-screenshot")) o->window_shot = v, ++i;
        else if (!strcmp(a, "--save-as")) o->save_as = v, ++i;
        else if (!strcmp(a, "--pick")) {
            if (cli_parse_floats(v, o->pick, 2) != 2 || o->pick[0] < 0 || o->pick[1] < 0)
                return cli_fail(CLI_USAGE, "view: --pick wants X,Y window pixels, got \"%s\"", v);
            o->pick_set = true, ++i;
        }
        else if (!strcmp(a, "--device")) o->device = v, ++i;
        else if (!strcmp(a, "--validate")) o->validate = true;
        else if (!strcmp(a, "--verbose")) o->verbose = true;
        else if (!strcmp(a, "--no-panel")) o->no_panel = true;
        else if (!strcmp(a, "--trace")) o->trace = true;
        else if (!strcmp(a, "--adaptive")) {
            if (strcmp(v, "on") && strcmp(v, "off"))
                return cli_fail(CLI_USAGE, "view: --adaptive wants on or off, got \"%s\"", v);
            o->fixed_scale = !strcmp(v, "off"), ++i;
        } else if (!strcmp(a, "--orbit")) {
            if (!cli_parse_int(v, 1, 100000, &o->orbit))
                return cli_fail(CLI_USAGE, "view: --orbit wants a frame count from 1 to 100000, got \"%s\"", v);
            ++i;
        }
        else if (!strcmp(a, "--pipeline-cache")) o->pipeline_cache = strcmp(v, "off") ? v : "", ++i;
        else if (cli_material_arg("view", a, &o->material) != CLI_OK) return CLI_USAGE;
    }
    if (!o->material) {
        usage(stderr);
        return CLI_USAGE;
    }
    o->scene = nacre_scene_file_is_scene(o->material);
    if (o->scene && sc.mesh_set)
        return cli_fail(CLI_USAGE, "view: --mesh does not apply to a scene file: the scene names its meshes");
    if (o->scene && o->beat == 1) return cli_fail(CLI_USAGE, "view: --beat does not apply to a scene file");
    o->view_set = sc.view_set, o->light_set = sc.light_set;
    o->shadows = sc.shadows;
    o->tonemap = look.tonemap, o->tonemap_set = look.tonemap_set;
    o->exposure = (float)look.exposure, o->exposure_set = look.exposure_set;
    o->mesh = sc.mesh, o->width = sc.width, o->height = sc.height, o->view_n = sc.view_n;
    memcpy(o->view, sc.view, sizeof o->view);
    memcpy(o->light, sc.light, sizeof o->light);
    return CLI_OK;
}

int cli_view(int argc, char **argv)
{
    view_opts o;
    cli_env env = {.intensity = 1};
    int rc = parse(argc, argv, &o, &env);
    if (rc != CLI_OK) return rc < 0 ? CLI_OK : rc;
    o.env_path = env.path, o.env_intensity = env.intensity, o.env_rotation = env.rotation;
    const char *shots[2] = {o.screenshot, o.window_shot};
    for (int i = 0; i < 2; ++i)
        if (shots[i] && !cli_png_or_exr(shots[i])) {
            return cli_fail(CLI_USAGE, "view: screenshot \"%s\" must end in .png or .exr", shots[i]);
        }
    return view_run(&o);
}
