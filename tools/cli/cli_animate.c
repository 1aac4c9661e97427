/* render --animate's objects (cli_animate.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_animate.h"
#include "nacre/util.h"

int cli_anim_open_mesh(cli_anim *s, const char *cmd, const char *path, const char *want, nacre_mesh *mesh)
{
    memset(s, 0, sizeof *s);
    cli_anim_item *it = &s->item[0];
    int rc = cli_open_clip(cmd, path, want, mesh, &it->anim, &it->clip);
    if (rc != CLI_OK) return rc;
    it->mesh = mesh, s->count = 1;
    s->span = nacre_anim_clip_end(it->anim, it->clip) - nacre_anim_clip_start(it->anim, it->clip);
    return CLI_OK;
}

int cli_anim_open_scene(cli_anim *s, const char *cmd, const nacre_scene *scene, const char *want)
{
    memset(s, 0, sizeof *s);
    for (uint32_t i = 0; i < scene->object_count; i++) {
        const nacre_scene_object *o = &scene->objects[i];
        if (!o->mesh_path) continue;
        if (s->count == CLI_ANIM_MAX_OBJECTS)
            return cli_fail(CLI_FAIL, "%s: more than %d animated objects", cmd, CLI_ANIM_MAX_OBJECTS);
        cli_anim_item *it = &s->item[s->count];
        nacre_error err = {0};
        if (nacre_anim_load_part(o->mesh_path, o->mesh, o->gltf_group, o->placement, &it->anim, &err) != NACRE_OK)
            return cli_fail(CLI_FAIL, "%s: %s: %s", cmd, o->name, err.message);
        if (nacre_anim_clip_count(it->anim) == 0) { /* a still glTF object */
            nacre_anim_destroy(it->anim);
            it->anim = NULL;
            continue;
        }
        int rc = cli_clip_index(cmd, o->mesh_path, want, it->anim, &it->clip);
        if (rc != CLI_OK) return rc;
        it->object = i, it->mesh = o->mesh;
        s->span = fmax(s->span, nacre_anim_clip_end(it->anim, it->clip) - nacre_anim_clip_start(it->anim, it->clip));
        s->count++;
    }
    if (!s->count) return cli_fail(CLI_FAIL, "%s: --animate: no object of %s has an animation to play", cmd, scene->path);
    return CLI_OK;
}

int cli_anim_attach(cli_anim *s, nacre_renderer *r, bool gpu)
{
    for (uint32_t i = 0; gpu && i < s->count; i++) {
        nacre_error err = {0};
        s->item[i].gpu = nacre_renderer_attach_anim(r, s->item[i].object, s->item[i].anim, &err) == NACRE_OK;
        if (!s->item[i].gpu) cli_error("warning: object %u posed on the CPU: %s", s->item[i].object, err.message);
    }
    return CLI_OK;
}

bool cli_anim_frame(cli_anim *s, nacre_renderer *r, int f, int n)
{
    const double start = nacre_now_ms(), t = s->span * (double)f / (double)n;
    for (uint32_t i = 0; i < s->count; i++) {
        cli_anim_item *it = &s->item[i];
        const double t0 = nacre_anim_clip_start(it->anim, it->clip), t1 = nacre_anim_clip_end(it->anim, it->clip);
        const double at = t0 + (t1 > t0 ? fmod(t, t1 - t0) : 0);
        nacre_error err = {0};
        nacre_result res = it->gpu ? nacre_renderer_pose_object(r, it->object, it->clip, at, &err)
                                   : nacre_anim_pose(it->anim, it->clip, at, it->mesh, &err);
        if (res == NACRE_OK && !it->gpu)
            res = nacre_renderer_update_object_vertices(r, it->object, it->mesh->vertices, it->mesh->vertex_count, &err);
        if (res != NACRE_OK) {
            cli_error("%s", err.message);
            return false;
        }
    }
    if (s->pose_count < NACRE_STATS_MAX_FRAMES) s->pose_ms[s->pose_count++] = nacre_now_ms() - start;
    return true;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

double cli_anim_median_pose_ms(cli_anim *s)
{
    if (!s->pose_count) return 0;
    qsort(s->pose_ms, (size_t)s->pose_count, sizeof *s->pose_ms, cmp_double);
    return s->pose_ms[s->pose_count / 2];
}

uint32_t cli_anim_gpu_count(const cli_anim *s)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < s->count; i++) n += s->item[i].gpu;
    return n;
}

void cli_anim_finish(cli_anim *s)
{
    for (uint32_t i = 0; i < s->count; i++) nacre_anim_destroy(s->item[i].anim);
    memset(s, 0, sizeof *s);
}
