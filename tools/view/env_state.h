/* `nacre view`'s environment (env_state.c): the installed HDRIs, the one lighting the view (from
 * --env, a dropped file or the list), its intensity and rotation, and what frames take from it.
 * No window or ImGui here (env_panel.c draws its controls), so tests drive it directly. */
#ifndef NACRE_VIEW_ENV_STATE_H
#define NACRE_VIEW_ENV_STATE_H

#include <stdbool.h>

#include "nacre/nacre.h"

#define VIEW_ENV_MAX_INSTALLED 16
#define VIEW_ENV_PATH_MAX 1024

typedef struct view_env {
    char path[VIEW_ENV_PATH_MAX];  /* "" : none */
    float intensity, rotation;     /* --env-intensity, --env-rotation (degrees) */
    nacre_image img;               /* the loaded image: new SH terms when intensity or rotation move */
    float sh[NACRE_ENV_SH][3];
    nacre_env_specular spec;
    int installed_count;           /* Blender's studio-light worlds (blender-data), sorted; none if absent */
    char installed[VIEW_ENV_MAX_INSTALLED][VIEW_ENV_PATH_MAX];
    char error[512];               /* the last load's failure, "" after a good one */
} view_env;

/* The installed HDRIs under `dirs` (NULL: blender-data's folders), and no environment yet. */
void view_env_init(view_env *e, const char *const *dirs);
/* Loads `path` (NULL or "": none): on failure the old one stays and e->error says why. */
bool view_env_load(view_env *e, const char *path);
/* New SH terms after e->intensity or e->rotation changed (the prefiltered map is read turned). */
void view_env_moved(view_env *e);
/* The environment into a frame (its SH terms, its specular), or nothing when none is loaded. */
void view_env_frame(const view_env *e, nacre_frame_desc *fd);
void view_env_free(view_env *e);
/* Whether path names an image the environment takes (.exr, .hdr, any case): a dropped file. */
bool view_env_is_image(const char *path);

#endif
