/* The panel's scene section: the objects, the one picked for editing (also by clicking it in the
 * view), and what each is made of. */
#include <stdio.h>
#include <stdlib.h>

#include "imgui_wrap.h"
#include "panel.h"

void view_panel_scene(const view_scene *s, view_panel_io *io)
{
    if (!s || !vg_header("Scene", true)) return;
    vg_text_wrapped("%s", s->path);
    vg_text_disabled("live: reloaded %u time%s; click an object to edit it", s->reloads, s->reloads == 1 ? "" : "s");
    if (s->error[0]) {
        vg_text_colored(1.0f, 0.45f, 0.4f, "%s", s->error);
        vg_text_disabled("(showing the last good scene)");
    }
    const nacre_scene *sc = s->scene;
    if (!sc) return;
    uint32_t n = sc->object_count;
    const char **names = calloc(n + 1, sizeof *names);
    if (!names) return;
    for (uint32_t i = 0; i < n; ++i) names[i] = sc->objects[i].name ? sc->objects[i].name : "object";
    names[n] = "(none)";
    int cur = s->selected >= 0 ? s->selected : (int)n;
    if (vg_combo("object", &cur, names, (int)n + 1) && cur < (int)n) io->pick = cur;
    free(names);
    const nacre_object_stats *os = io->stats && s->selected >= 0 && (uint32_t)s->selected < io->stats->object_count
                                       ? &io->stats->objects[s->selected]
                                       : NULL;
    if (os) {
        vg_text("%s: %d layers, %s", os->material, os->layer_count, os->lighting);
        if (os->lightmap_size)
            vg_text("light maps %dx%d through %s, %u update%s", os->lightmap_size, os->lightmap_size, os->lightmap_uv,
                    os->lightmap_updates, os->lightmap_updates == 1 ? "" : "s");
    }
    for (uint32_t i = 0; i < n; ++i) {
        const nacre_scene_object *o = &sc->objects[i];
        if (o->material_from_gltf) vg_text_disabled("  %s: from its glTF material (not editable)", o->name ? o->name : "");
    }
    if (sc->notes[0]) vg_text_disabled("%s", sc->notes);
}
