/* nacre-embed: nacre drawing into an application's own frame.
 *
 * The application owns everything Vulkan: its instance (validation and synchronization
 * validation with --validate, its own messenger counting the errors), its 1.3 device with
 * dynamicRendering and synchronization2, its queue, its colour and depth images, its command
 * buffers and fences, 1 to 4 frames in flight, and its own mesh (a flat-shaded green cube, its
 * own pipeline). nacre runs on those handles (nacre_vulkan_external) and, each frame, records its
 * object into the application's command buffer after the cube (nacre_renderer_record),
 * depth-tested against it, in one world: the application's view-projection is nacre_camera_eval
 * of the camera nacre is given. Then the application blits the frame into its swapchain and
 * presents (a GLFW window), or, with --headless, reads the last frame back into --out.
 * docs/embedding.md walks through it. Exit 0, or 1 with a message on any failure or validation
 * error, 2 on bad arguments. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_cube.h"
#include "app_frame.h"
#include "app_vulkan.h"
#include "nacre/nacre.h"
#include "nacre/util.h"
#include "nacre/vulkan.h"
#ifdef NACRE_EXAMPLE_WINDOW
#include "app_window.h"
#endif

/* The application's choice of formats; nacre builds its pipelines for them. */
static const VkFormat COLOR_FORMAT = VK_FORMAT_R8G8B8A8_SRGB, DEPTH_FORMAT = VK_FORMAT_D32_SFLOAT;
static const float CLEAR[4] = {0.015f, 0.016f, 0.02f, 1.0f}; /* opaque: the picture is the frame */
static const float CUBE_COLOUR[3] = {0.05f, 0.6f, 0.1f};

typedef struct options {
    const char *material, *mesh, *out;
    int width, height;
    bool validate, headless;
    long frames;             /* 0: until the window closes */
    uint32_t in_flight;
    bool draw_app, draw_nacre; /* --only: the test's reference images of each alone */
} options;

static int usage(const char *why)
{
    if (why) fprintf(stderr, "nacre-embed: %s\n", why);
    fprintf(stderr,
            "usage: nacre-embed [--material FILE] [--mesh NAME|FILE] [--size N|WxH] [--validate]\n"
            "                   [--frames N] [--frames-in-flight 1..%d] [--headless --out FILE.png]\n"
            "                   [--only app|nacre]\n",
            APP_MAX_FRAMES_IN_FLIGHT);
    return 2;
}

static int parse(int argc, char **argv, options *o)
{
    *o = (options){.material = NACRE_EXAMPLE_MATERIAL, .mesh = "sphere", .width = 640, .height = 480,
                   .in_flight = 2, .draw_app = true, .draw_nacre = true};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        bool takes = strcmp(a, "--material") == 0 || strcmp(a, "--mesh") == 0 || strcmp(a, "--size") == 0 ||
                     strcmp(a, "--frames") == 0 || strcmp(a, "--frames-in-flight") == 0 ||
                     strcmp(a, "--out") == 0 || strcmp(a, "--only") == 0;
        if (takes && !v) {
            fprintf(stderr, "nacre-embed: %s needs a value\n", a);
            return usage(NULL);
        }
        char *end = NULL;
        if (strcmp(a, "--validate") == 0) o->validate = true;
        else if (strcmp(a, "--headless") == 0) o->headless = true;
        else if (strcmp(a, "--material") == 0) o->material = v;
        else if (strcmp(a, "--mesh") == 0) o->mesh = v;
        else if (strcmp(a, "--out") == 0) o->out = v;
        else if (strcmp(a, "--size") == 0) {
            int w = (int)strtol(v, &end, 10), h = w;
            if (*end == 'x') h = (int)strtol(end + 1, &end, 10);
            if (*end || w < 16 || h < 16 || w > 8192 || h > 8192) return usage("--size: N or WxH, 16 to 8192");
            o->width = w, o->height = h;
        } else if (strcmp(a, "--frames") == 0) {
            o->frames = strtol(v, &end, 10);
            if (*end || o->frames < 1) return usage("--frames: a count of at least 1");
        } else if (strcmp(a, "--frames-in-flight") == 0) {
            long n = strtol(v, &end, 10);
            if (*end || n < 1 || n > APP_MAX_FRAMES_IN_FLIGHT) return usage("--frames-in-flight: 1 to 4");
            o->in_flight = (uint32_t)n;
        } else if (strcmp(a, "--only") == 0) {
            if (strcmp(v, "app") != 0 && strcmp(v, "nacre") != 0) return usage("--only: app or nacre");
            o->draw_app = strcmp(v, "app") == 0;
            o->draw_nacre = !o->draw_app;
        } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(NULL);
            exit(0);
        } else {
            fprintf(stderr, "nacre-embed: unknown option \"%s\"\n", a);
            return usage(NULL);
        }
        if (takes) ++i;
    }
    if (o->headless && (!o->out || !o->frames)) return usage("--headless needs --frames N and --out FILE.png");
    if (!o->headless && o->out) return usage("--out is for --headless runs");
#ifndef NACRE_EXAMPLE_WINDOW
    if (!o->headless) return usage("built without GLFW: only --headless runs");
#endif
    return 0;
}

/* One world for both: nacre's orbit camera, panned left of the nacre object, with the
 * application's cube to its left and nearer the camera, so it hides part of the object. */
static void place(const nacre_mesh *mesh, long frame, int w, int h, nacre_frame_desc *fd, app_cube_place *cube)
{
    float c[3], s = 0, diag = 0;
    for (int i = 0; i < 3; ++i) {
        float half = 0.5f * (mesh->bounds_max[i] - mesh->bounds_min[i]);
        c[i] = 0.5f * (mesh->bounds_max[i] + mesh->bounds_min[i]);
        s = fmaxf(s, half);
        diag += half * half;
    }
    memset(fd, 0, sizeof *fd);
    fd->camera.yaw_deg = 10.0f * sinf(0.03f * (float)frame); /* a slow sway: the view changes every frame */
    fd->camera.pitch_deg = 10.0f;
    fd->camera.distance = 3.8f * sqrtf(diag);
    fd->camera.target[0] = -0.65f * s;
    float eye[3];
    nacre_camera_eval(&fd->camera, mesh->bounds_min, mesh->bounds_max, w, h, cube->view_proj, eye);
    /* Clear of a sphere of the largest half-extent (the object, if round), nearer the camera and
     * overlapping its left edge on screen. */
    cube->centre[0] = c[0] - 0.95f * s;
    cube->centre[1] = c[1] - 0.1f * s;
    cube->centre[2] = c[2] + 1.3f * s;
    cube->half = 0.4f * s;
    memcpy(cube->colour, CUBE_COLOUR, sizeof cube->colour);
    nacre_light_direction(35.0f, 40.0f, cube->light); /* nacre's default light */
}

typedef struct app {
    options o;
    app_vk vk;
    app_frames frames;
    app_cube cube;
    app_buffer readback;
    nacre_context *ctx;
    nacre_renderer *r;
    nacre_mesh *mesh;
    uint32_t errors; /* the application's messenger's count, at the end */
#ifdef NACRE_EXAMPLE_WINDOW
    app_window win;
#endif
} app;

static int fail(const char *what, const char *why)
{
    fprintf(stderr, "nacre-embed: %s: %s\n", what, why);
    return 1;
}

static int setup(app *a)
{
    char msg[512] = "";
    app_vk_desc vd = {.validate = a->o.validate};
#ifdef NACRE_EXAMPLE_WINDOW
    if (!a->o.headless) {
        if (!app_window_open(&a->win, a->o.width, a->o.height, msg, sizeof msg)) return fail("window", msg);
        vd.instance_extensions = app_window_instance_extensions(&vd.instance_extension_count);
        vd.swapchain = true;
        vd.create_surface = app_window_create_surface;
        vd.user = &a->win;
    }
#endif
    if (!app_vk_create(&vd, &a->vk, msg, sizeof msg)) return fail("vulkan", msg);
    fprintf(stderr, "nacre-embed: %s, %dx%d, %u frame%s in flight%s\n", a->vk.device_name, a->o.width, a->o.height,
            a->o.in_flight, a->o.in_flight > 1 ? "s" : "", a->o.validate ? ", validation on" : "");
#ifdef NACRE_EXAMPLE_WINDOW
    if (!a->o.headless && !app_window_swapchain(&a->win, &a->vk, msg, sizeof msg)) return fail("swapchain", msg);
#endif
    if (!app_frames_create(&a->vk, a->o.in_flight, (uint32_t)a->o.width, (uint32_t)a->o.height, COLOR_FORMAT,
                           DEPTH_FORMAT, &a->frames, msg, sizeof msg) ||
        !app_cube_create(a->vk.device, COLOR_FORMAT, DEPTH_FORMAT, &a->cube, msg, sizeof msg))
        return fail("setup", msg);
    if (a->o.headless && !app_buffer_create(&a->vk, (VkDeviceSize)a->o.width * (VkDeviceSize)a->o.height * 4,
                                            VK_BUFFER_USAGE_TRANSFER_DST_BIT, &a->readback))
        return fail("setup", "creating the read-back buffer failed");

    /* nacre on the application's handles. */
    nacre_error err = {0};
    nacre_vulkan_external ext = {a->vk.instance, a->vk.physical, a->vk.device, a->vk.queue, a->vk.queue_family};
    if (nacre_context_create(&(nacre_context_desc){.external = &ext}, &a->ctx, &err) != NACRE_OK)
        return fail("nacre context", err.message);
    nacre_material *m = NULL;
    if (nacre_material_load(a->o.material, &m, &err) != NACRE_OK) return fail(a->o.material, err.message);
    nacre_result res = nacre_mesh_is_builtin(a->o.mesh) ? nacre_mesh_create_builtin(a->o.mesh, &a->mesh, &err)
                                                        : nacre_mesh_load(a->o.mesh, &a->mesh, &err);
    if (res != NACRE_OK) {
        nacre_material_destroy(m);
        return fail(a->o.mesh, err.message);
    }
    nacre_renderer_desc rd = {.material = m, .mesh = a->mesh, .width = a->o.width, .height = a->o.height,
                              .path = NACRE_PATH_FRAGMENT, .frames_in_flight = a->o.in_flight};
    res = nacre_renderer_create(a->ctx, &rd, &a->r, &err);
    nacre_material_destroy(m);
    if (res != NACRE_OK) return fail("nacre renderer", err.message);
    return 0;
}

/* The last frame's texels (8-bit sRGB) as nacre's linear float image, written to --out. */
static int write_out(app *a)
{
    nacre_image img = {a->o.width, a->o.height, malloc((size_t)a->o.width * (size_t)a->o.height * 4 * sizeof(float))};
    if (!img.rgba) return fail("read-back", "out of memory");
    const uint8_t *t = a->readback.mapped;
    for (size_t i = 0; i < (size_t)a->o.width * (size_t)a->o.height * 4; ++i)
        img.rgba[i] = i % 4 == 3 ? (float)t[i] / 255.0f : (float)nacre_srgb_decode(t[i] / 255.0);
    nacre_error err = {0};
    nacre_result r = nacre_image_write(a->o.out, &img, &err);
    nacre_image_free(&img);
    return r == NACRE_OK ? 0 : fail(a->o.out, err.message);
}

#ifdef NACRE_EXAMPLE_WINDOW
/* After a resize: the frames in flight finish first, so no old swapchain image is in use. */
static int resize(app *a)
{
    char msg[256] = "";
    vkQueueWaitIdle(a->vk.queue);
    return app_window_swapchain(&a->win, &a->vk, msg, sizeof msg) ? 0 : fail("swapchain", msg);
}
#endif

static int frame(app *a, long i)
{
    VkDevice dev = a->vk.device;
    app_slot *s = &a->frames.slots[i % a->frames.count];
    /* The slot's previous frame (frames_in_flight frames ago) is done: its command buffer, its
     * images and nacre's ring slot for it may be used again. */
    if (vkWaitForFences(dev, 1, &s->fence, VK_TRUE, UINT64_MAX) != VK_SUCCESS) return fail("frame", "fence wait failed");
    uint32_t image = 0;
#ifdef NACRE_EXAMPLE_WINDOW
    if (!a->o.headless) {
        if (!a->win.swapchain) return resize(a); /* minimized */
        VkResult ar = vkAcquireNextImageKHR(dev, a->win.swapchain, UINT64_MAX, s->acquired, VK_NULL_HANDLE, &image);
        if (ar == VK_ERROR_OUT_OF_DATE_KHR) return resize(a);
        if (ar != VK_SUCCESS && ar != VK_SUBOPTIMAL_KHR) return fail("frame", "vkAcquireNextImageKHR failed");
    }
#endif
    vkResetFences(dev, 1, &s->fence);
    vkResetCommandBuffer(s->cmd, 0);
    VkCommandBufferBeginInfo bi = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                   .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    vkBeginCommandBuffer(s->cmd, &bi);
    nacre_frame_desc fd;
    app_cube_place cube;
    place(a->mesh, i, a->o.width, a->o.height, &fd, &cube);
    app_frame_begin_pass(s->cmd, s, CLEAR);
    if (a->o.draw_app) app_cube_draw(&a->cube, s->cmd, &cube);
    app_frame_end_pass(s->cmd);
    if (a->o.draw_nacre) {
        app_frame_hand_to_nacre(s->cmd, s);
        nacre_vk_target target = {s->color.view, COLOR_FORMAT, s->depth.view, DEPTH_FORMAT,
                                  VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, s->color.width, s->color.height};
        nacre_error err = {0};
        if (nacre_renderer_record(a->r, s->cmd, &fd, &target, &err) != NACRE_OK) {
            vkEndCommandBuffer(s->cmd);
            return fail("nacre_renderer_record", err.message);
        }
    }
    bool last = a->o.frames && i == a->o.frames - 1;
#ifdef NACRE_EXAMPLE_WINDOW
    if (!a->o.headless) app_frame_blit(s->cmd, s, a->win.images[image], a->win.extent);
#endif
    if (a->o.headless && last) app_frame_copy_out(s->cmd, s, a->readback.buffer);
    if (vkEndCommandBuffer(s->cmd) != VK_SUCCESS) return fail("frame", "vkEndCommandBuffer failed");
    VkCommandBufferSubmitInfo cbi = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO, .commandBuffer = s->cmd};
    VkSubmitInfo2 si = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO_2, .commandBufferInfoCount = 1, .pCommandBufferInfos = &cbi};
#ifdef NACRE_EXAMPLE_WINDOW
    VkSemaphoreSubmitInfo wait = {.sType = VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO, .semaphore = s->acquired,
                                  .stageMask = VK_PIPELINE_STAGE_2_BLIT_BIT};
    VkSemaphoreSubmitInfo signal = {.sType = VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO,
                                    .semaphore = a->win.rendered[image],
                                    .stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT};
    if (!a->o.headless) {
        si.waitSemaphoreInfoCount = si.signalSemaphoreInfoCount = 1;
        si.pWaitSemaphoreInfos = &wait;
        si.pSignalSemaphoreInfos = &signal;
    }
#endif
    /* nacre's commands go to the context's queue: this one. */
    if (vkQueueSubmit2(a->vk.queue, 1, &si, s->fence) != VK_SUCCESS) return fail("frame", "vkQueueSubmit2 failed");
#ifdef NACRE_EXAMPLE_WINDOW
    if (!a->o.headless) {
        VkPresentInfoKHR pi = {.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR, .waitSemaphoreCount = 1,
                               .pWaitSemaphores = &a->win.rendered[image], .swapchainCount = 1,
                               .pSwapchains = &a->win.swapchain, .pImageIndices = &image};
        VkResult pr = vkQueuePresentKHR(a->vk.queue, &pi);
        if (pr == VK_ERROR_OUT_OF_DATE_KHR || pr == VK_SUBOPTIMAL_KHR) return resize(a);
        if (pr != VK_SUCCESS) return fail("frame", "vkQueuePresentKHR failed");
    }
#endif
    return 0;
}

static int run(app *a)
{
    for (long i = 0; a->o.frames == 0 || i < a->o.frames; ++i) {
#ifdef NACRE_EXAMPLE_WINDOW
        if (!a->o.headless && app_window_should_close(&a->win)) break;
#endif
        int rc = frame(a, i);
        if (rc) return rc;
    }
    if (vkQueueWaitIdle(a->vk.queue) != VK_SUCCESS) return fail("frame", "vkQueueWaitIdle failed");
    return a->o.headless ? write_out(a) : 0;
}

static void teardown(app *a)
{
    if (a->vk.device) vkDeviceWaitIdle(a->vk.device);
    /* nacre first: its objects live on the application's device. */
    nacre_renderer_destroy(a->r);
    nacre_context_destroy(a->ctx);
    nacre_mesh_destroy(a->mesh);
    if (a->vk.device) {
        app_buffer_destroy(a->vk.device, &a->readback);
        app_cube_destroy(a->vk.device, &a->cube);
        app_frames_destroy(a->vk.device, &a->frames);
#ifdef NACRE_EXAMPLE_WINDOW
        app_window_drop_swapchain(&a->win, a->vk.device);
#endif
    }
    a->errors = app_vk_destroy(&a->vk); /* destroying the device reports objects left on it */
#ifdef NACRE_EXAMPLE_WINDOW
    if (!a->o.headless) app_window_close(&a->win);
#endif
}

int main(int argc, char **argv)
{
    static app a;
    int rc = parse(argc, argv, &a.o);
    if (rc) return rc;
    rc = setup(&a);
    if (!rc) rc = run(&a);
    teardown(&a);
    if (a.errors) {
        fprintf(stderr, "nacre-embed: %u validation error%s (above)\n", a.errors, a.errors > 1 ? "s" : "");
        return 1;
    }
    if (!rc && a.o.headless) fprintf(stderr, "nacre-embed: %ld frames, wrote %s\n", a.o.frames, a.o.out);
    return rc;
}
