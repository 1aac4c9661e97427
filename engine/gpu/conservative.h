/* Internal: conservative coverage for the light-map raster (VK_EXT_conservative_rasterization).
 *
 * Every triangle of a light map must own at least one texel. Without the extension the mesh
 * library guarantees it (the atlas's texel floor per chart and the skirts, nacre/mesh.h); with
 * it, the light-map raster also draws the triangles once overestimated, after the skirts and
 * the exact triangles and behind them in depth (passes.c), so a triangle that covers no texel
 * centre still writes the texels it touches, and no texel the exact draws cover changes.
 *
 * conservative.c is pure (no Vulkan calls: CPU tests link it through the nacre_variant object
 * library); conservative_probe.c asks the device. */
#ifndef NACRE_CONSERVATIVE_H
#define NACRE_CONSERVATIVE_H

#include <stdbool.h>

#include <vulkan/vulkan.h>

/* Why a context's light maps use the coverage they use. */
typedef enum nacre_coverage_why {
    NACRE_COVERAGE_ON = 0,      /* the extension is enabled: conservative */
    NACRE_COVERAGE_NOT_OFFERED, /* the device lacks it (lavapipe): skirts */
    NACRE_COVERAGE_OFF_DESC,    /* nacre_context_desc.no_conservative_raster */
    NACRE_COVERAGE_OFF_ENV,     /* $NACRE_CONSERVATIVE=0 */
    NACRE_COVERAGE_EXTERNAL,    /* the application's device: its enabled extensions cannot be seen */
    /* $NACRE_CONSERVATIVE=test-draws, for tests on devices without it: the conservative pass drawn
     * with an exact raster (skirts' coverage; the same light maps, the draws and shaders run). */
    NACRE_COVERAGE_TEST_DRAWS
} nacre_coverage_why;

typedef struct nacre_conservative {
    bool enabled; /* the extension is enabled on the device, and the light maps overestimate */
    bool draws;   /* the light-map raster draws the conservative pass (enabled, or test-draws) */
    nacre_coverage_why why;
    /* The device's VkPhysicalDeviceConservativeRasterizationPropertiesEXT (where offered). */
    float overestimation;       /* primitiveOverestimationSize, pixels past each edge */
    float extra_max;            /* maxExtraPrimitiveOverestimationSize */
    bool degenerate_rasterized; /* degenerateTrianglesRasterized: zero-area-after-snap triangles kept */
} nacre_conservative;

/* The light-map raster's depth target where the conservative pass is drawn: the exact draws
 * (skirts, triangles) write z = 0 first, the conservative pass z = 0.5 after them with the test
 * LESS_OR_EQUAL, so the early depth test keeps it to the texels nothing else covers and its
 * fragment shader runs for those alone. */
#define NACRE_LM_DEPTH_FORMAT VK_FORMAT_D16_UNORM

/* The decision: the extension where the device offers it, unless the desc or $NACRE_CONSERVATIVE
 * ("0", "off", "no", "false") turns it off; an embedded context never (external); "test-draws"
 * as said above. */
nacre_coverage_why nacre_conservative_decide(bool offered, bool external, bool desc_off, const char *env);

/* The rasterization state's pNext chain for a light-map pipeline: `info` filled (overestimate,
 * no extra size) and put before `next` when c says enabled and `conservative` asks for it;
 * else `next` itself, the pipeline unchanged. */
const void *nacre_conservative_chain(const nacre_conservative *c, bool conservative,
                                     VkPipelineRasterizationConservativeStateCreateInfoEXT *info, const void *next);

/* "conservative" or "skirts" (the stats' and nacre check's word), and a sentence why. */
const char *nacre_conservative_name(const nacre_conservative *c);
const char *nacre_conservative_reason(nacre_coverage_why why);

/* conservative_probe.c: whether `pd` offers the extension, and its properties into *c. */
bool nacre_conservative_probe(VkPhysicalDevice pd, nacre_conservative *c);
/* ... and *c for a context on `pd`: probed, decided ($NACRE_CONSERVATIVE read here). */
void nacre_conservative_init(nacre_conservative *c, VkPhysicalDevice pd, bool external, bool desc_off);

#endif
