/* render --animate (cli_animate.c): the animated objects of a mesh file or of a scene, posed
 * each frame by the GPU's skin pass (nacre_renderer_pose_object) or, with --skin cpu, by the CPU
 * (nacre_anim_pose, the reference, and the vertices uploaded). */
#ifndef NACRE_CLI_ANIMATE_H
#define NACRE_CLI_ANIMATE_H

#include <stdbool.h>

#include "nacre/nacre.h"
#include "nacre/scene.h"

#define CLI_ANIM_MAX_OBJECTS 256

typedef struct cli_anim_item {
    uint32_t object;  /* the renderer's */
    nacre_anim *anim;
    uint32_t clip;
    nacre_mesh *mesh; /* the object's mesh (the CPU path poses it in place) */
    bool gpu;         /* posed by the skin pass */
} cli_anim_item;

typedef struct cli_anim {
    cli_anim_item item[CLI_ANIM_MAX_OBJECTS];
    uint32_t count;
    double span;      /* seconds: the longest clip, which the frames play once */
    double pose_ms[NACRE_STATS_MAX_FRAMES]; /* CPU ms a frame: the poses (GPU: palettes) and uploads */
    int pose_count;
} cli_anim;

/* A mesh file's clip `want` (NULL: the first) for object 0. */
int cli_anim_open_mesh(cli_anim *s, const char *cmd, const char *path, const char *want, nacre_mesh *mesh);
/* Every glTF object of the scene whose file has animations, each on its file's clip `want`;
 * CLI_FAIL when none has one. */
int cli_anim_open_scene(cli_anim *s, const char *cmd, const nacre_scene *scene, const char *want);
/* The skin pass for every object (gpu), or none; an object the pass cannot pose falls back to
 * the CPU with a note on stderr. */
int cli_anim_attach(cli_anim *s, nacre_renderer *r, bool gpu);
/* Frame f of n: scene time f/n of the span, each object at that time within its own clip (looped). */
bool cli_anim_frame(cli_anim *s, nacre_renderer *r, int f, int n);
double cli_anim_median_pose_ms(cli_anim *s);
/* How many objects the skin pass poses. */
uint32_t cli_anim_gpu_count(const cli_anim *s);
void cli_anim_finish(cli_anim *s);

#endif
