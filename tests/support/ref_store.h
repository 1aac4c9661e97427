/* Converged CPU references (nacre/ref.h) kept as committed data, for the tests that compare the
 * GPU against them. A reference costs seconds to minutes on the CPU and depends only on its
 * inputs, so each is stored once under tests/data/ref/<key>.exr, the key a hash of everything
 * that determines it:
 *   - the reference's own code: the sources of engine/ref and of what it calls to turn a
 *     material into numbers (parameters, camera, texture decoding, the layout headers), hashed
 *     at build time (ref_code_hash.cmake);
 *   - the material as the writer writes it (every key, defaults filled in), with each texture
 *     path replaced by a hash of the file's bytes;
 *   - the mesh's vertices and indices, the size, the frame (camera, lights), the tolerance and
 *     the light-map size.
 * Any change to one of them gives another key, so a stored image is never used for inputs it
 * was not made from; a key with no stored image is computed (and said so).
 *
 * NACRE_REF_DATA selects what happens (tools/refdata.sh runs the suites with it):
 *   unset or "use"  read the stored image; compute the missing ones (a line per case says so);
 *   "require"       read the stored image; a missing one fails the case, naming the command that
 *                   writes it (the suite's setting: the data must follow the code, and the suite
 *                   stays as fast as the data makes it);
 *   "write"         compute every reference and store it (atomically), appending each key
 *                   used to $NACRE_REF_DATA_USED when that is set (the script prunes the rest);
 *   "check"         compute every reference and fail the case when it differs from the stored
 *                   one by more than the store's precision (half-float EXR) or none is stored.
 * EXR holds half floats: a stored reference is within 2^-11 relative (about 5e-4) of the
 * computed one, against test tolerances of 7e-3 and more. */
#ifndef NACRE_REF_STORE_H
#define NACRE_REF_STORE_H

#include <stdbool.h>
#include <stdint.h>

#include "nacre/nacre.h"
#include "nacre/ref.h"

typedef enum rt_ref_origin {
    RT_REF_STORED = 0, /* read from tests/data/ref */
    RT_REF_COMPUTED    /* rendered now (and stored or checked, as NACRE_REF_DATA asks) */
} rt_ref_origin;

/* The key of desc's reference (see above); false when an input cannot be read (a texture). */
bool rt_ref_key(const nacre_ref_desc *desc, uint64_t *key, nacre_error *err);

/* nacre_ref_render through the store. `origin` (optional) says where the image came from. On
 * NACRE_REF_DATA=check a mismatch fails with NACRE_ERROR_INVALID_ARGUMENT and says by how
 * much. desc->stats is filled only for a computed reference (zeroed for a stored one). */
nacre_result rt_ref_render(const nacre_ref_desc *desc, nacre_image *out, rt_ref_origin *origin, nacre_error *err);

#endif
