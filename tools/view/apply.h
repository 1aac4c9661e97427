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

#endif
