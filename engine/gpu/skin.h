/* Internal: the skin pass of an object (skin.c), skinning and morphing on the GPU before its
 * light maps. renderer.h's nacre_object holds one where nacre_renderer_attach_anim made it. */
#ifndef NACRE_SKIN_H
#define NACRE_SKIN_H

#include "renderer.h"

struct nacre_skin;
void nacre_skin_destroy(nacre_renderer *r, struct nacre_skin *s);
/* The object's vertex buffer was replaced (a rebuilt object took the skin over). */
void nacre_skin_rebind(nacre_renderer *r, nacre_object *o);
/* Whether a pose waits for the object's skin pass. */
bool nacre_skin_pending(const nacre_object *o);
/* Records the skin pass into r->rec (a pose waits) and the barrier before the vertices are read. */
void nacre_skin_dispatch(nacre_renderer *r, nacre_object *o);

#endif
