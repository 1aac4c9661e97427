/* The viewer panel's "Look" section: the display transform and the shadows (look.h). Apart
 * from look.c so that the look's logic is tested without ImGui (test_view_look). */
#include "imgui_wrap.h"
#include "look.h"

bool view_look_panel(view_look *l, bool *relight)
{
    *relight = false;
    if (!vg_header("Look", true)) return false;
    static const char *const ops[] = {"neutral", "none", "aces", "agx"}; /* nacre_tonemap's order */
    int op = (int)l->tonemap;
    bool changed = false;
    if (vg_combo("tone map", &op, ops, 4)) l->tonemap = (nacre_tonemap)op, changed = true;
    vg_tooltip("the window's and the PNG screenshots' display transform, as nacre render --tonemap");
    changed |= vg_slider_float("exposure", &l->exposure, -10, 10, "%+.2f EV", false);
    vg_tooltip("scales the light by 2^EV before the tone map (nacre render --exposure)");
    if (vg_checkbox("shadows", &l->shadows)) *relight = changed = true;
    vg_tooltip("every light's shadow maps (nacre render --shadows); on: each light's own setting");
    return changed;
}
