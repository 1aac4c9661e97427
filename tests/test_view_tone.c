/* The viewer's tone pass (tools/view/tone_pass.c, shaders/tonemap.comp.glsl) on the GPU, no
 * window: the engine's image of the heart, lit brightly so that it spans the operators' toes and
 * shoulders, mapped by the pass under each operator and several exposures and read back, against
 * nacre_image_tonemap (the CLI's PNG) on the same pixels: one formula source, compiled twice, so
 * only float against double may differ. Prints what the pass costs at 1280 x 800 per operator
 * (timestamps, median of 9): a measurement, not asserted. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/vulkan.h"
#include "render_util.h"
#include "testlib.h"
#include "tone_pass.h"

static float half_to_float(uint16_t h)
{
    int e = (h >> 10) & 31, m = h & 1023;
    float v = e == 0 ? ldexpf((float)m, -24) : e == 31 ? (m ? NAN : INFINITY) : ldexpf((float)(m | 1024), e - 25);
    return (h & 0x8000) ? -v : v;
}

typedef struct gpu {
    VkDevice dev;
    VkQueue queue;
    VkCommandPool pool;
    VkCommandBuffer cmd;
    VkQueryPool stamps;
    VkBuffer buf;
    VkDeviceMemory buf_mem;
    double ns_per_tick;
} gpu;

static bool gpu_init(gpu *g, nacre_context *ctx, const view_swap *swap, VkDeviceSize bytes)
{
    g->dev = nacre_vk_device(ctx), g->queue = nacre_vk_queue(ctx);
    VkPhysicalDeviceProperties pp;
    vkGetPhysicalDeviceProperties(nacre_vk_physical_device(ctx), &pp);
    g->ns_per_tick = pp.limits.timestampPeriod;
    VkCommandPoolCreateInfo pi = {.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                  .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                  .queueFamilyIndex = nacre_vk_queue_family(ctx)};
    VkCommandBufferAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                      .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY, .commandBufferCount = 1};
    VkQueryPoolCreateInfo qi = {.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO, .queryType = VK_QUERY_TYPE_TIMESTAMP,
                                .queryCount = 2};
    VkBufferCreateInfo bi = {.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO, .size = bytes,
                             .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT};
    if (vkCreateCommandPool(g->dev, &pi, NULL, &g->pool) != VK_SUCCESS) return false;
    ai.commandPool = g->pool;
    if (vkAllocateCommandBuffers(g->dev, &ai, &g->cmd) != VK_SUCCESS ||
        vkCreateQueryPool(g->dev, &qi, NULL, &g->stamps) != VK_SUCCESS || vkCreateBuffer(g->dev, &bi, NULL, &g->buf) != VK_SUCCESS)
        return false;
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(g->dev, g->buf, &req);
    uint32_t type;
    if (!view_swap_memory_type(swap, req.memoryTypeBits,
                               VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, &type))
        return false;
    VkMemoryAllocateInfo mi = {.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, .allocationSize = req.size,
                               .memoryTypeIndex = type};
    return vkAllocateMemory(g->dev, &mi, NULL, &g->buf_mem) == VK_SUCCESS &&
           vkBindBufferMemory(g->dev, g->buf, g->buf_mem, 0) == VK_SUCCESS;
}

static void gpu_finish(gpu *g)
{
    if (!g->dev) return;
    vkDeviceWaitIdle(g->dev);
    if (g->buf) vkDestroyBuffer(g->dev, g->buf, NULL);
    if (g->buf_mem) vkFreeMemory(g->dev, g->buf_mem, NULL);
    if (g->stamps) vkDestroyQueryPool(g->dev, g->stamps, NULL);
    if (g->pool) vkDestroyCommandPool(g->dev, g->pool, NULL);
}

/* One pass over the renderer's image (`held`: marked as being redrawn); with `out`, its result
 * read back as float RGBA. The pass's GPU time in *ms. */
static bool run_pass(gpu *g, view_tone *t, nacre_renderer *r, nacre_image *out, double *ms, bool held)
{
    nacre_vk_image_info c = nacre_renderer_vk_color(r);
    view_source in = {c.image, c.layout, c.format, c.width, c.height, 0, held}, res;
    nacre_error err = {0};
    VkCommandBufferBeginInfo bi = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                   .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    if (vkResetCommandBuffer(g->cmd, 0) != VK_SUCCESS || vkBeginCommandBuffer(g->cmd, &bi) != VK_SUCCESS) return false;
    vkCmdResetQueryPool(g->cmd, g->stamps, 0, 2);
    vkCmdWriteTimestamp(g->cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, g->stamps, 0);
    if (view_tone_record(t, g->cmd, &in, &res, &err) != NACRE_OK) {
        fprintf(stderr, "tone pass: %s\n", err.message);
        return false;
    }
    vkCmdWriteTimestamp(g->cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, g->stamps, 1);
    if (out) {
        view_swap_barrier(g->cmd, res.image, 0, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL,
                          VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                          VK_ACCESS_TRANSFER_READ_BIT);
        VkBufferImageCopy bc = {.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                                .imageExtent = {res.width, res.height, 1}};
        vkCmdCopyImageToBuffer(g->cmd, res.image, VK_IMAGE_LAYOUT_GENERAL, g->buf, 1, &bc);
        VkBufferMemoryBarrier hb = {.sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER,
                                    .srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT, .dstAccessMask = VK_ACCESS_HOST_READ_BIT,
                                    .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                    .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .buffer = g->buf, .size = VK_WHOLE_SIZE};
        vkCmdPipelineBarrier(g->cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, NULL, 1, &hb, 0,
                             NULL);
    }
    VkSubmitInfo si = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO, .commandBufferCount = 1, .pCommandBuffers = &g->cmd};
    if (vkEndCommandBuffer(g->cmd) != VK_SUCCESS || vkQueueSubmit(g->queue, 1, &si, VK_NULL_HANDLE) != VK_SUCCESS ||
        vkQueueWaitIdle(g->queue) != VK_SUCCESS)
        return false;
    uint64_t ts[2];
    if (vkGetQueryPoolResults(g->dev, g->stamps, 0, 2, sizeof ts, ts, sizeof ts[0],
                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT) != VK_SUCCESS)
        return false;
    *ms = (double)(ts[1] - ts[0]) * g->ns_per_tick * 1e-6;
    if (!out) return true;
    void *p;
    if (vkMapMemory(g->dev, g->buf_mem, 0, VK_WHOLE_SIZE, 0, &p) != VK_SUCCESS) return false;
    out->width = (int)res.width, out->height = (int)res.height;
    out->rgba = malloc((size_t)res.width * res.height * 4 * sizeof(float));
    const uint16_t *h = p;
    for (size_t i = 0; out->rgba && i < (size_t)res.width * res.height * 4; ++i) out->rgba[i] = half_to_float(h[i]);
    vkUnmapMemory(g->dev, g->buf_mem);
    return out->rgba != NULL;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void test_tone_pass(nacre_context *ctx)
{
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    if (!rt_load("materials/heart.json", "heart", &m, &mesh)) return;
    const int W = 160, H = 100;
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    /* A light of 12: the lit side far above 1 (every shoulder), the far side in the toes. */
    nacre_frame_desc f = {.light_count = 1, .lights[0] = rt_dir_light(35, 40, 12, 1, 1, 1)};
    nacre_image lin = {0};
    bool ok = nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = W, .height = H}, &r,
                                    &err) == NACRE_OK &&
              nacre_renderer_render(r, &f, &err) == NACRE_OK && nacre_renderer_read_image(r, &lin, &err) == NACRE_OK;
    CHECK_MSG(ok, "%s", err.message);
    view_swap swap = {.physical = nacre_vk_physical_device(ctx), .device = nacre_vk_device(ctx)};
    vkGetPhysicalDeviceMemoryProperties(swap.physical, &swap.mem);
    view_tone t = {0};
    gpu g = {0};
    ok = ok && view_tone_create(&t, &swap, &err) == NACRE_OK && gpu_init(&g, ctx, &swap, (VkDeviceSize)1280 * 800 * 8);
    CHECK_MSG(ok, "%s", err.message);
    double peak = 0;
    for (size_t i = 0; ok && i < (size_t)W * H; ++i) peak = fmax(peak, lin.rgba[i * 4]);
    const float evs[] = {-3, 0, 2.5f};
    for (int op = 0; ok && op < 4; ++op)
        for (int e = 0; e < 3; ++e) {
            t.op = (nacre_tonemap)op, t.exposure = evs[e];
            nacre_image gpu_img = {0}, cpu = {W, H, malloc((size_t)W * H * 4 * sizeof(float))};
            double ms;
            CHECK(cpu.rgba && run_pass(&g, &t, r, &gpu_img, &ms, false));
            if (!cpu.rgba || !gpu_img.rgba) break;
            memcpy(cpu.rgba, lin.rgba, (size_t)W * H * 4 * sizeof(float));
            nacre_image_tonemap(&cpu, (nacre_tonemap)op, evs[e]);
            double worst = 0, spread = 0;
            for (size_t i = 0; i < (size_t)W * H * 4; ++i) {
                if (i % 4 == 3) continue;
                worst = fmax(worst, fabs(gpu_img.rgba[i] - cpu.rgba[i]));
                spread = fmax(spread, cpu.rgba[i]);
            }
            printf("%-7s at %+.1f EV: GPU pass against nacre_image_tonemap, largest difference %.5f (values up to %.3f; "
                   "linear input up to %.1f)\n", nacre_tonemap_name((nacre_tonemap)op), evs[e], worst, spread, peak);
            /* Half-float storage (11 bits) and float against double: within a quarter of an 8-bit code. */
            CHECK_MSG(worst < 1.0 / 1024, "%s %+.1f EV: %.5f", nacre_tonemap_name((nacre_tonemap)op), evs[e], worst);
            nacre_image_free(&gpu_img), nacre_image_free(&cpu);
        }
    CHECK(peak > 4);
    /* Held (the viewer's bands under way, bands.h): the last picture it made, not the
     * renderer's image as it is now (another view). */
    nacre_image before = {0}, held = {0}, now = {0};
    nacre_frame_desc turned = f;
    turned.camera.yaw_deg = 120;
    double held_ms;
    ok = ok && run_pass(&g, &t, r, &before, &held_ms, false) && nacre_renderer_render(r, &turned, &err) == NACRE_OK &&
         run_pass(&g, &t, r, &held, &held_ms, true) && run_pass(&g, &t, r, &now, &held_ms, false);
    CHECK_MSG(ok, "held: %s", err.message);
    if (ok) {
        double kept = rt_max_diff(&held, &before), moved = rt_max_diff(&now, &before);
        CHECK_MSG(kept == 0 && moved > 0.01, "held: the last picture kept (diff %g; the new view's differs by %g)", kept,
                  moved);
        printf("held: the last picture shown (diff %g), the new view's once fed (diff %g)\n", kept, moved);
    }
    nacre_image_free(&before), nacre_image_free(&held), nacre_image_free(&now);
    nacre_renderer_destroy(r), r = NULL;
    /* The cost at a window's size: 1280 x 800 (1024000 pixels), the median of 9 passes. */
    ok = ok && nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = 1280, .height = 800},
                                     &r, &err) == NACRE_OK &&
         nacre_renderer_render(r, &f, &err) == NACRE_OK;
    CHECK_MSG(ok, "%s", err.message);
    for (int op = 0; ok && op < 4; ++op) {
        double ms[9];
        t.op = (nacre_tonemap)op, t.exposure = 0;
        for (int i = 0; ok && i < 9; ++i) ok = run_pass(&g, &t, r, NULL, &ms[i], false);
        if (!ok) break;
        qsort(ms, 9, sizeof ms[0], cmp_double);
        printf("tone pass at 1280x800, %-7s: median %.2f ms of GPU time (min %.2f, max %.2f; the copy in and the "
               "dispatch)\n", nacre_tonemap_name((nacre_tonemap)op), ms[4], ms[0], ms[8]);
    }
    gpu_finish(&g);
    view_tone_destroy(&t);
    nacre_renderer_destroy(r);
    nacre_image_free(&lin);
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_view_tone");
    nacre_context *ctx = rt_context_create();
    NT_RUN_WITH(test_tone_pass, ctx);
    rt_context_finish(ctx);
    return nt_finish("test_view_tone");
}
