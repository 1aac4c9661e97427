/* The viewer's look: tone map, exposure and shadows (look.h). */
#include <string.h>
#include <strings.h>

#include "look.h"

void view_look_init(view_look *l, nacre_light_shadows shadows)
{
    memset(l, 0, sizeof *l);
    l->tonemap = NACRE_TONEMAP_NEUTRAL;
    l->shadows = shadows != NACRE_SHADOWS_OFF;
    l->forced = shadows;
}

void view_look_seed_scene(view_look *l, const nacre_scene *s)
{
    if (!s) return;
    if (s->has_tonemap && !l->tonemap_set) l->tonemap = s->tonemap;
    if (s->has_exposure && !l->exposure_set) l->exposure = s->exposure;
}

void view_look_frame(const view_look *l, nacre_frame_desc *fd)
{
    nacre_light_shadows all = !l->shadows ? NACRE_SHADOWS_OFF : l->forced == NACRE_SHADOWS_ON ? NACRE_SHADOWS_ON
                                                                                                : NACRE_SHADOWS_DEFAULT;
    if (all == NACRE_SHADOWS_DEFAULT) return; /* each light its own (a scene's "shadows") */
    for (int i = 0; i < fd->light_count && i < NACRE_MAX_LIGHTS; ++i) fd->lights[i].shadows = all;
}

void view_look_image(const view_look *l, const char *path, nacre_image *img)
{
    size_t n = path ? strlen(path) : 0;
    if (n >= 4 && !strcasecmp(path + n - 4, ".exr")) return; /* scene-referred, as nacre render's */
    nacre_image_tonemap(img, l->tonemap, l->exposure);
}
