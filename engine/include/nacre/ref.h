/* nacre/ref.h - the converged CPU reference renderer (`nacre ref`).
 *
 * Evaluates exactly the model of docs/technique.md in double precision on the CPU, with every
 * approximation replaced by its converged form: Poisson discs by the exact disc integral over
 * the bilinearly reconstructed texture (sampled densely until the change falls under the
 * tolerance), light maps at high resolution with the same propagation, no early termination, no
 * mip shortcuts. It casts rays against the mesh for UV and tangent frame per pixel, so it shares
 * no rasterization with the GPU path. Deterministic for a given thread count and inputs.
 * Same inputs as nacre_renderer_render: material, mesh, size, camera, lights.
 */
#ifndef NACRE_REF_H
#define NACRE_REF_H

#include "nacre/nacre.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Called from the calling thread with the fraction done (0..1); return false to cancel (the
 * render then fails with NACRE_ERROR_INVALID_ARGUMENT, "cancelled by the progress callback"). */
typedef bool (*nacre_ref_progress_fn)(void *user, double fraction_done);

/* What a render did, for reports (optional output). */
typedef struct nacre_ref_stats {
    int lightmap_size;         /* the reference's light-map resolution; 0 when none was needed */
    int threads;
    uint64_t disc_integrals;   /* disc means computed */
    uint64_t disc_samples;     /* integrand evaluations in them */
    uint64_t unconverged;      /* disc means that reached the sample cap before the tolerance */
    double seconds;            /* wall time */
} nacre_ref_stats;

typedef struct nacre_ref_desc {
    const nacre_material *material; /* required */
    const nacre_mesh *mesh;         /* required */
    int width, height;              /* default 512 x 512 */
    nacre_frame_desc frame;         /* camera and lights, as for the GPU renderer */
    int threads;                    /* 0: the number of online CPUs */
    double tolerance;               /* disc-integral convergence, linear units; 0: 1e-4 */
    int lightmap_size;              /* 0: a documented high resolution that keeps 64 layers within a
                                       few GiB (the implementation says which: 2048, or the
                                       material's size if larger; its memory does not grow
                                       with the layer count: docs/performance.md) */
    nacre_ref_progress_fn progress;
    void *progress_user;
    nacre_ref_stats *stats;         /* optional: filled on success (added field) */
} nacre_ref_desc;

nacre_result nacre_ref_render(const nacre_ref_desc *desc, nacre_image *out, nacre_error *err);

#ifdef __cplusplus
}
#endif
#endif
