/* Conservative light-map coverage (conservative.h): the decision and the pipeline chain, pure.
 *
 * From the extension's spec: in overestimate mode a fragment is made for every pixel any part of
 * the triangle touches (edges and corners included; primitiveOverestimationSize may widen the
 * triangle further), the tie-breaking rule does not apply (both triangles of a shared edge write
 * its pixels), and a triangle that is zero-area after snapping is culled unless
 * degenerateTrianglesRasterized. With one sample the attributes are still interpolated at the
 * pixel centre, which may lie outside the triangle: they are extrapolated along its plane
 * (lightmap.frag's conservative variant bounds that). No extra overestimation is asked for:
 * touching is enough for a texel of its own, and more would reach into the atlas padding that
 * belongs to the gutter dilation. */
#include <ctype.h>
#include <string.h>

#include "conservative.h"

static bool says_off(const char *env)
{
    static const char *const OFF[] = {"0", "off", "no", "false"};
    if (!env) return false;
    for (size_t i = 0; i < sizeof OFF / sizeof OFF[0]; ++i) {
        size_t n = strlen(OFF[i]), k = 0;
        while (k < n && env[k] && tolower((unsigned char)env[k]) == OFF[i][k]) ++k;
        if (k == n && env[k] == 0) return true;
    }
    return false;
}

nacre_coverage_why nacre_conservative_decide(bool offered, bool external, bool desc_off, const char *env)
{
    if (external) return NACRE_COVERAGE_EXTERNAL;
    if (env && strcmp(env, "test-draws") == 0) return NACRE_COVERAGE_TEST_DRAWS;
    if (!offered) return NACRE_COVERAGE_NOT_OFFERED;
    if (desc_off) return NACRE_COVERAGE_OFF_DESC;
    if (says_off(env)) return NACRE_COVERAGE_OFF_ENV;
    return NACRE_COVERAGE_ON;
}

const void *nacre_conservative_chain(const nacre_conservative *c, bool conservative,
                                     VkPipelineRasterizationConservativeStateCreateInfoEXT *info, const void *next)
{
    if (!conservative || !c || !c->enabled) return next;
    *info = (VkPipelineRasterizationConservativeStateCreateInfoEXT){
        .sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_CONSERVATIVE_STATE_CREATE_INFO_EXT,
        .pNext = next,
        .conservativeRasterizationMode = VK_CONSERVATIVE_RASTERIZATION_MODE_OVERESTIMATE_EXT,
        .extraPrimitiveOverestimationSize = 0.0f};
    return info;
}

const char *nacre_conservative_name(const nacre_conservative *c) { return c && c->enabled ? "conservative" : "skirts"; }

const char *nacre_conservative_reason(nacre_coverage_why why)
{
    switch (why) {
    case NACRE_COVERAGE_ON:
        return "VK_EXT_conservative_rasterization: the skirts and the triangles, then every texel a triangle "
               "touches that they left empty";
    case NACRE_COVERAGE_NOT_OFFERED:
        return "the device lacks VK_EXT_conservative_rasterization: the packer's texel floor per chart and the "
               "skirts";
    case NACRE_COVERAGE_OFF_DESC:
        return "conservative rasterization turned off (nacre_context_desc.no_conservative_raster): the packer's "
               "texel floor and the skirts";
    case NACRE_COVERAGE_OFF_ENV:
        return "conservative rasterization turned off ($NACRE_CONSERVATIVE): the packer's texel floor and the skirts";
    case NACRE_COVERAGE_TEST_DRAWS:
        return "$NACRE_CONSERVATIVE=test-draws: the conservative pass drawn with an exact raster, under the "
               "packer's texel floor and the skirts";
    case NACRE_COVERAGE_EXTERNAL:
        return "the application's device (its enabled extensions cannot be seen): the packer's texel floor and "
               "the skirts";
    }
    return "?";
}
