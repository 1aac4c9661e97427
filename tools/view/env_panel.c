/* The viewer panel's environment section: a list of the installed HDRIs (a dropped .exr/.hdr
 * joins it as the current one), intensity and rotation sliders. */
#include <string.h>

#include "env_panel.h"
#include "imgui_wrap.h"

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

bool view_env_panel(view_env *e)
{
    if (!vg_header("Environment", true)) return false;
    const char *items[VIEW_ENV_MAX_INSTALLED + 2];
    int n = 0, cur = 0;
    items[n++] = "none";
    for (int i = 0; i < e->installed_count; ++i) {
        if (!strcmp(e->installed[i], e->path)) cur = n;
        items[n++] = base_name(e->installed[i]);
    }
    if (e->path[0] && cur == 0) cur = n, items[n++] = base_name(e->path); /* dropped or --env */
    bool changed = false;
    int pick = cur;
    if (vg_combo("HDRI", &pick, items, n) && pick != cur && pick <= e->installed_count)
        changed = view_env_load(e, pick == 0 ? NULL : e->installed[pick - 1]);
    vg_tooltip(e->installed_count ? "Blender's studio-light worlds (blender-data); drop an .exr or .hdr on the window"
                                  : "none installed (blender-data); drop an .exr or .hdr on the window");
    if (e->path[0]) {
        bool moved = vg_slider_float("intensity", &e->intensity, 0, 16, "%.2f", true);
        moved |= vg_slider_float("rotation", &e->rotation, -180, 180, "%.0f deg", false);
        if (moved) view_env_moved(e), changed = true;
    }
    if (e->error[0]) vg_text_colored(1.0f, 0.45f, 0.4f, "%s", e->error);
    return changed;
}
