/* Conservative light-map coverage (conservative.h): what the device offers. */
#include <stdlib.h>
#include <string.h>

#include "conservative.h"

bool nacre_conservative_probe(VkPhysicalDevice pd, nacre_conservative *c)
{
    uint32_t n = 0;
    if (vkEnumerateDeviceExtensionProperties(pd, NULL, &n, NULL) != VK_SUCCESS) return false;
    VkExtensionProperties *props = calloc(n ? n : 1, sizeof *props);
    if (!props) return false;
    VkResult r = vkEnumerateDeviceExtensionProperties(pd, NULL, &n, props);
    bool offered = false;
    for (uint32_t i = 0; (r == VK_SUCCESS || r == VK_INCOMPLETE) && i < n; ++i)
        offered |= strcmp(props[i].extensionName, VK_EXT_CONSERVATIVE_RASTERIZATION_EXTENSION_NAME) == 0;
    free(props);
    if (!offered) return false;
    VkPhysicalDeviceConservativeRasterizationPropertiesEXT cp = {
        .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CONSERVATIVE_RASTERIZATION_PROPERTIES_EXT};
    VkPhysicalDeviceProperties2 p2 = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, .pNext = &cp};
    vkGetPhysicalDeviceProperties2(pd, &p2);
    c->overestimation = cp.primitiveOverestimationSize;
    c->extra_max = cp.maxExtraPrimitiveOverestimationSize;
    c->degenerate_rasterized = cp.degenerateTrianglesRasterized;
    return true;
}

void nacre_conservative_init(nacre_conservative *c, VkPhysicalDevice pd, bool external, bool desc_off)
{
    *c = (nacre_conservative){0};
    bool offered = !external && nacre_conservative_probe(pd, c);
    c->why = nacre_conservative_decide(offered, external, desc_off, getenv("NACRE_CONSERVATIVE"));
    c->enabled = c->why == NACRE_COVERAGE_ON;
    c->draws = c->enabled || c->why == NACRE_COVERAGE_TEST_DRAWS;
}
