/* `nacre view`'s environment: see env_state.h. */
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "env_state.h"

/* Where Debian's blender-data puts its studio-light worlds (unversioned, and versioned). */
static const char *const BLENDER_DIRS[] = {"/usr/share/blender/datafiles/studiolights/world",
                                           "/usr/share/blender/*/datafiles/studiolights/world", NULL};

static int by_name(const void *a, const void *b) { return strcmp((const char *)a, (const char *)b); }

void view_env_init(view_env *e, const char *const *dirs)
{
    memset(e, 0, sizeof *e);
    e->intensity = 1;
    for (const char *const *d = dirs ? dirs : BLENDER_DIRS; *d; ++d) {
        char pattern[VIEW_ENV_PATH_MAX];
        snprintf(pattern, sizeof pattern, "%s/*.exr", *d);
        glob_t g;
        if (glob(pattern, 0, NULL, &g) != 0) continue;
        for (size_t i = 0; i < g.gl_pathc && e->installed_count < VIEW_ENV_MAX_INSTALLED; ++i)
            snprintf(e->installed[e->installed_count++], VIEW_ENV_PATH_MAX, "%s", g.gl_pathv[i]);
        globfree(&g);
    }
    qsort(e->installed, (size_t)e->installed_count, VIEW_ENV_PATH_MAX, by_name);
}

bool view_env_load(view_env *e, const char *path)
{
    if (!path || !*path) {
        nacre_image_free(&e->img);
        nacre_env_specular_free(&e->spec);
        memset(e->sh, 0, sizeof e->sh);
        e->path[0] = e->error[0] = 0;
        return true;
    }
    nacre_image img = {0};
    nacre_env_specular spec = {0};
    float sh[NACRE_ENV_SH][3];
    nacre_error err = {0};
    if (nacre_image_read(path, &img, &err) != NACRE_OK ||
        nacre_env_irradiance_sh(&img, e->intensity, e->rotation, sh, &err) != NACRE_OK ||
        nacre_env_specular_make(&img, &spec, &err) != NACRE_OK) {
        nacre_image_free(&img);
        snprintf(e->error, sizeof e->error, "environment %.200s: %.290s", path, err.message);
        return false;
    }
    nacre_image_free(&e->img);
    nacre_env_specular_free(&e->spec);
    e->img = img, e->spec = spec;
    memcpy(e->sh, sh, sizeof sh);
    snprintf(e->path, sizeof e->path, "%s", path);
    e->error[0] = 0;
    return true;
}

void view_env_moved(view_env *e)
{
    /* From the prefiltered map's level 0 (the image box-filtered to 256 x 128): nine terms see
     * nothing finer, and it is 16 times fewer pixels than a 1024 x 512 HDRI while a slider moves. */
    nacre_image l0 = {e->spec.width, e->spec.height, e->spec.rgba[0]};
    if (e->img.rgba && l0.rgba) nacre_env_irradiance_sh(&l0, e->intensity, e->rotation, e->sh, NULL);
}

void view_env_frame(const view_env *e, nacre_frame_desc *fd)
{
    if (!e->img.rgba) return;
    memcpy(fd->env_sh, e->sh, sizeof fd->env_sh);
    fd->env_specular = &e->spec;
    fd->env_intensity = e->intensity, fd->env_rotation_deg = e->rotation;
}

void view_env_free(view_env *e)
{
    nacre_image_free(&e->img);
    nacre_env_specular_free(&e->spec);
}

bool view_env_is_image(const char *path)
{
    size_t n = strlen(path);
    return n > 4 && (!strcasecmp(path + n - 4, ".exr") || !strcasecmp(path + n - 4, ".hdr"));
}
