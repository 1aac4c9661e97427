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

#endif
