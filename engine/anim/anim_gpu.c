/* What the GPU skin pass needs of an animation (anim_internal.h): the rig's vertices before
 * their morphs and skins, made once, and per frame the palette of the pose. */
#include <math.h>
#include <string.h>

#include "anim_internal.h"
#include "error.h"

nacre_result nacre_anim_gpu(nacre_anim *a, const nacre_io_gltf_rig_gpu **out, nacre_error *err)
{
    if (!a || !out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_anim_gpu: no animation");
    if (!a->gpu_built) {
        char msg[NACRE_ERROR_MESSAGE_MAX];
        if (nacre_io_gltf_rig_gpu_build(&a->rig, &a->gpu, msg, sizeof msg) != 0)
            return NACRE_ERR(err, NACRE_ERROR_MESH, "%s", msg);
        a->gpu_built = true;
    }
    *out = &a->gpu;
    return NACRE_OK;
}

nacre_result nacre_anim_palette(nacre_anim *a, uint32_t clip, double t, float *matrices, float *weights,
                                nacre_error *err)
{
    if (!a || !a->gpu_built || clip >= a->rig.clip_count || !isfinite(t))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_anim_palette: clip %u of %u, or no GPU rig", clip,
                         a ? a->rig.clip_count : 0);
    nacre_anim_sample_pose(a, clip, t);
    char msg[NACRE_ERROR_MESSAGE_MAX];
    if (nacre_io_gltf_rig_palette(&a->rig, &a->gpu, a->pose, matrices, weights, msg, sizeof msg) != 0)
        return NACRE_ERR(err, NACRE_ERROR_MESH, "%s", msg);
    if (a->placed) /* the scene's placement after every node's and joint's matrix */
        for (uint32_t s = 0; s < a->gpu.slot_count; s++) {
            float *M = matrices + 16 * (size_t)s, o[16];
            for (int c = 0; c < 4; c++)
                for (int r = 0; r < 4; r++) {
                    double v = 0;
                    for (int k = 0; k < 4; k++) v += a->placement[4 * k + r] * M[4 * c + k];
                    o[4 * c + r] = (float)v;
                }
            memcpy(M, o, sizeof o);
        }
    return NACRE_OK;
}

bool nacre_anim_mirrored(const nacre_anim *a)
{
    if (!a->placed) return false;
    const double *P = a->placement;
    const double det = P[0] * (P[5] * P[10] - P[9] * P[6]) - P[4] * (P[1] * P[10] - P[9] * P[2]) +
                       P[8] * (P[1] * P[6] - P[5] * P[2]);
    return det < 0;
}
