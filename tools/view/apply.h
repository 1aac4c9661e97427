/* `nacre view`: the document onto the renderer (apply.c). No window here: a test drives it. */
#ifndef NACRE_VIEW_APPLY_H
#define NACRE_VIEW_APPLY_H

#include <stdbool.h>

#include "document.h"
#include "nacre/nacre.h"

/* Puts what the document shows on screen. A renderer that has the document's mesh at
 * width x height takes the material in place (nacre_renderer_set_material: a slider reads no
 * texture, a file saved on disk is read again); otherwise a new renderer replaces *renderer
 * (the old one destroyed) and *replaced is set. On failure *renderer stays as it was and the
 * document says why (view_doc_build_failed). */
bool view_apply(nacre_context *ctx, nacre_renderer **renderer, view_doc *d, int width, int height, bool *replaced);
/* Same, but a new renderer for a light-map material is made in normal-taps (*previewed set):
 * a frame at once, without the light maps' cost; the next view_apply puts the material in
 * place, light maps and all, on the same renderer. previewed NULL: view_apply. */
/* Light-map passes per engine frame (nacre_renderer_desc.lightmap_steps): one, the smallest
 * bound; under a still view a staged frame costs that pass alone (docs/performance.md). */
#define VIEW_LIGHTMAP_STEPS 1
/* ... and at most this many texels a pass (a 512^2 map's pass whole, a 2048^2 one in 16 bands):
 * about 50 ms of lavapipe per step for the heavier passes. */
#define VIEW_LIGHTMAP_TEXELS (512u * 512u)

bool view_apply_preview(nacre_context *ctx, nacre_renderer **renderer, view_doc *d, int width, int height,
                        bool *replaced, bool *previewed);

/* The same split for a worker thread (builder.h): an edit the renderer takes in place
 * (nacre_renderer_takes_in_place) is put there now (VIEW_APPLY_DONE); anything needing new
 * resources comes back as the description of a new renderer (VIEW_APPLY_BUILD: *desc, its
 * material in *owned, the caller's to free; *previewed as view_apply_preview sets it when
 * `preview`). Not in place unless allow_in_place: while a build is under way an edit goes to a
 * newer build, or the one under way would swap in without it. VIEW_APPLY_FAILED: the document says why. The caller reports the build's end with
 * view_apply_built. */
typedef enum view_apply_step { VIEW_APPLY_FAILED, VIEW_APPLY_DONE, VIEW_APPLY_BUILD } view_apply_step;
view_apply_step view_apply_plan(nacre_renderer *renderer, view_doc *d, int width, int height, bool preview,
                                bool allow_in_place, nacre_renderer_desc *desc, nacre_material **owned, bool *previewed);
/* A build view_apply_plan asked for ended: ok (the renderer is on screen), or failed with message. */
void view_apply_built(view_doc *d, bool ok, const char *message, bool on_screen);

#endif
