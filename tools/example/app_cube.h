/* The example application's own drawing: a flat-shaded cube with its own pipeline (dynamic
 * rendering, depth-tested), recorded into the application's render pass before nacre's objects. */
#ifndef APP_CUBE_H
#define APP_CUBE_H

#include <stdbool.h>
#include <stddef.h>
#include <vulkan/vulkan.h>

typedef struct app_cube {
    VkShaderModule vs, fs;
    VkPipelineLayout layout;
    VkPipeline pipeline;
} app_cube;

typedef struct app_cube_place {
    float view_proj[16]; /* column-major, Vulkan clip space */
    float centre[3], half;
    float colour[3];     /* linear RGB */
    float light[3];      /* towards the light */
} app_cube_place;

bool app_cube_create(VkDevice device, VkFormat color_format, VkFormat depth_format, app_cube *out, char *msg,
                     size_t len);
/* Inside a dynamic rendering pass with viewport and scissor set. */
void app_cube_draw(const app_cube *c, VkCommandBuffer cmd, const app_cube_place *place);
void app_cube_destroy(VkDevice device, app_cube *c);

#endif
