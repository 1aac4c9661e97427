/* A context on the application's own Vulkan objects (nacre_context_desc.external), made by the
 * example application's setup code (tools/example/app_vulkan.c; validation per $NACRE_VALIDATE,
 * its messenger counting the errors): nacre_renderer_render works on it and gives the image a
 * context of nacre's own gives; bad handles are refused; destroying the context leaves the
 * application's instance and device working, with none of nacre's objects left on the device
 * (the validation layer reports those when the application destroys it). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_vulkan.h"
#include "nacre/nacre.h"
#include "nacre/vulkan.h"
#include "render_util.h"
#include "testlib.h"

static bool app_create(app_vk *vk)
{
    const char *v = getenv("NACRE_VALIDATE");
    char msg[512] = "";
    if (app_vk_create(&(app_vk_desc){.validate = v && *v && strcmp(v, "0") != 0}, vk, msg, sizeof msg)) return true;
    fprintf(stderr, "the application's Vulkan: %s\n", msg);
    app_vk_destroy(vk);
    return false;
}

/* The device still works once nacre is gone from it; then the application destroys it all and
 * its messenger has seen no validation error. */
static void app_finish(app_vk *vk)
{
    VkFence fence = VK_NULL_HANDLE;
    VkFenceCreateInfo fi = {.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    CHECK(vkCreateFence(vk->device, &fi, NULL, &fence) == VK_SUCCESS);
    CHECK(vkQueueWaitIdle(vk->queue) == VK_SUCCESS);
    vkDestroyFence(vk->device, fence, NULL);
    uint32_t errors = app_vk_destroy(vk);
    CHECK_MSG(errors == 0, "the application's messenger saw %u validation errors", errors);
}

static nacre_vulkan_external handles(const app_vk *vk)
{
    return (nacre_vulkan_external){vk->instance, vk->physical, vk->device, vk->queue, vk->queue_family};
}

static bool render(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, nacre_image *out)
{
    nacre_frame_desc fd = {.camera = {.yaw_deg = 20, .pitch_deg = 10}};
    return rt_render(ctx, m, mesh, 96, 96, NACRE_PATH_FRAGMENT, &fd, out, NULL);
}

/* One frame through nacre_renderer_render on the application's device, against the same frame
 * on a context nacre made itself (same driver: the same image). */
static void test_external_render(const nacre_material *m, const nacre_mesh *mesh, const nacre_image *own)
{
    app_vk vk;
    if (!app_create(&vk)) {
        CHECK(false);
        return;
    }
    nacre_vulkan_external ext = handles(&vk);
    nacre_context *ctx = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_context_create(&(nacre_context_desc){.external = &ext, .validate = true}, &ctx, &err);
    CHECK_MSG(r == NACRE_OK, "%s", err.message);
    if (r == NACRE_OK) {
        CHECK(nacre_vk_instance(ctx) == vk.instance && nacre_vk_device(ctx) == vk.device);
        CHECK(nacre_vk_physical_device(ctx) == vk.physical && nacre_vk_queue(ctx) == vk.queue);
        CHECK(nacre_vk_queue_family(ctx) == vk.queue_family && nacre_vk_surface(ctx) == VK_NULL_HANDLE);
        CHECK_STR_CONTAINS(vk.device_name, nacre_context_device_name(ctx));
        /* The application's messenger sees the messages: nacre has none and counts none. */
        CHECK(!nacre_context_validation_enabled(ctx) && nacre_context_validation_errors(ctx) == 0);
        nacre_image img = {0};
        bool ok = render(ctx, m, mesh, &img);
        CHECK(ok);
        if (ok) {
            rt_image_info info = rt_inspect(&img);
            CHECK_MSG(info.covered > info.pixels / 5 && info.nonfinite == 0, "covered %zu of %zu, %zu non-finite",
                      info.covered, info.pixels, info.nonfinite);
            nacre_image_diff d;
            CHECK(nacre_image_compare(&img, own, &d, NULL) == NACRE_OK);
            CHECK_MSG(d.max_abs < 1e-3, "external vs own context: max |d| %.3g, PSNR %.1f dB", d.max_abs, d.psnr_db);
        }
        nacre_image_free(&img);
        nacre_context_destroy(ctx);
    }
    app_finish(&vk);
}

static void refused(const nacre_vulkan_external *ext, const nacre_vulkan_interop *interop, nacre_result want,
                    const char *says)
{
    nacre_context *ctx = (nacre_context *)1;
    nacre_error err = {0};
    nacre_result r = nacre_context_create(&(nacre_context_desc){.external = ext, .vulkan = interop}, &ctx, &err);
    CHECK_MSG(r == want, "%s: %s", nacre_result_name(r), err.message);
    CHECK(ctx == NULL);
    CHECK_STR_CONTAINS(err.message, says);
}

/* Bad handles are refused with a message, and the refusals leave the application's objects alone
 * (app_finish uses them, and the layer would report any destroyed twice). */
static void test_external_refused(void)
{
    app_vk vk;
    if (!app_create(&vk)) {
        CHECK(false);
        return;
    }
    nacre_vulkan_external ext = handles(&vk);
    nacre_vulkan_external no_device = ext;
    no_device.device = VK_NULL_HANDLE;
    refused(&no_device, NULL, NACRE_ERROR_INVALID_ARGUMENT, "all needed");
    nacre_vulkan_external bad_family = ext;
    bad_family.queue_family = 999;
    refused(&bad_family, NULL, NACRE_ERROR_INVALID_ARGUMENT, "queue family 999");
    nacre_vulkan_interop interop = {0};
    refused(&ext, &interop, NACRE_ERROR_INVALID_ARGUMENT, "application owns its surface");
    /* Two contexts on one device at once, each with its own pool and pipelines. */
    nacre_context *a = NULL, *b = NULL;
    CHECK(nacre_context_create(&(nacre_context_desc){.external = &ext}, &a, NULL) == NACRE_OK);
    CHECK(nacre_context_create(&(nacre_context_desc){.external = &ext}, &b, NULL) == NACRE_OK);
    nacre_context_destroy(a);
    nacre_context_destroy(b);
    app_finish(&vk);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_embed_context");
    nacre_error err = {0};
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    if (nacre_material_load(nt_src("materials/jelly.json"), &m, &err) != NACRE_OK ||
        nacre_mesh_create_builtin("sphere", &mesh, &err) != NACRE_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    /* The reference: the same frame on a context of nacre's own. */
    nacre_context *own_ctx = rt_context_create();
    nacre_image own = {0};
    if (!render(own_ctx, m, mesh, &own)) return 1;
    rt_context_finish(own_ctx);
    NT_RUN_WITH(test_external_render, m, mesh, &own);
    NT_RUN(test_external_refused);
    nacre_image_free(&own);
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
    return nt_finish("test_embed_context");
}
