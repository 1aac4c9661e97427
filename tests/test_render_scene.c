/* Several objects in one renderer: depth between objects, a scene of one equal to a material on
 * a mesh, per-object stats and leave-out, pipelines shared by equal variants, light maps
 * recomputed only for the objects that changed, set_material with its rollback, and
 * nacre_renderer_record into images the test owns (frames in flight, a material set in place
 * between them) against nacre_renderer_render. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/scene.h"
#include "nacre/vulkan.h"
#include "render_util.h"
#include "testlib.h"

#define SIZE 96

static nacre_mesh *sphere_at(float dx, float dz)
{
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    if (nacre_mesh_create_builtin("sphere", &m, &err) != NACRE_OK) {
        fprintf(stderr, "sphere: %s\n", err.message);
        exit(1);
    }
    for (uint32_t i = 0; i < m->vertex_count; ++i) m->vertices[i].position[0] += dx, m->vertices[i].position[2] += dz;
    m->bounds_min[0] += dx, m->bounds_max[0] += dx, m->bounds_min[2] += dz, m->bounds_max[2] += dz;
    return m;
}

/* A constant material of `layers` layers, base colour `rgb`, in `mode`. */
static nacre_material *material(int layers, float r, float g, float b, nacre_lighting mode)
{
    nacre_material *m = nacre_material_create_default(layers);
    m->lighting = mode;
    m->lightmap_size = 64;
    for (int k = 0; k < layers; ++k) {
        m->layers[k].base_color[0] = r, m->layers[k].base_color[1] = g, m->layers[k].base_color[2] = b;
        m->layers[k].opacity = k + 1 == layers ? 1.0f : 0.5f;
        if (k > 0) m->layers[k].depth_m = 0.001f;
    }
    return m;
}

typedef struct two_objects {
    nacre_mesh *mesh[3];
    nacre_material *mat[3];
    nacre_scene_object obj[3];
    nacre_scene scene;
} two_objects;

/* Red in front on the left (normal-taps), green behind on the right (light maps, 2 layers), and
 * optionally a third: a copy of the green one further right. */
static void make_scene(two_objects *t, uint32_t count)
{
    memset(t, 0, sizeof *t);
    t->mesh[0] = sphere_at(-0.03f, 0.03f);
    t->mesh[1] = sphere_at(0.03f, -0.03f);
    t->mesh[2] = sphere_at(0.09f, -0.03f);
    t->mat[0] = material(1, 1, 0, 0, NACRE_LIGHTING_NORMAL_TAPS);
    t->mat[1] = material(2, 0, 1, 0, NACRE_LIGHTING_LIGHTMAP);
    t->mat[2] = material(2, 0, 1, 0, NACRE_LIGHTING_LIGHTMAP);
    static char *names[3] = {"red", "green", "green-copy"};
    for (uint32_t i = 0; i < 3; ++i)
        t->obj[i] = (nacre_scene_object){.name = names[i], .mesh = t->mesh[i], .material = t->mat[i]};
    t->scene.objects = t->obj;
    t->scene.object_count = count;
}

static void free_scene(two_objects *t)
{
    for (int i = 0; i < 3; ++i) nacre_mesh_destroy(t->mesh[i]), nacre_material_destroy(t->mat[i]);
}

static nacre_renderer *make(nacre_context *ctx, const nacre_scene *s, nacre_shading_path path)
{
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_result res = nacre_renderer_create(
        ctx, &(nacre_renderer_desc){.scene = s, .width = SIZE, .height = SIZE, .path = path}, &r, &err);
    CHECK_MSG(res == NACRE_OK, "nacre_renderer_create: %s", err.message);
    return res == NACRE_OK ? r : NULL;
}

/* The scene of `count` objects and its renderer on the fragment path; NULL (the scene freed)
 * when the renderer fails. */
static nacre_renderer *open_scene(nacre_context *ctx, two_objects *t, uint32_t count)
{
    make_scene(t, count);
    nacre_renderer *r = make(ctx, &t->scene, NACRE_PATH_FRAGMENT);
    if (!r) free_scene(t);
    return r;
}

static bool frame(nacre_renderer *r, const nacre_frame_desc *f, nacre_image *img)
{
    nacre_error err = {0};
    nacre_result res = nacre_renderer_render(r, f, &err);
    if (res == NACRE_OK && img) res = nacre_renderer_read_image(r, img, &err);
    CHECK_MSG(res == NACRE_OK, "render: %s", err.message);
    return res == NACRE_OK;
}

static const float *px(const nacre_image *img, int x, int y) { return img->rgba + ((size_t)y * img->width + x) * 4; }

/* Mean colour of covered pixels in a column band [x0, x1) of the middle rows. */
static void band(const nacre_image *img, int x0, int x1, double out[4])
{
    memset(out, 0, 4 * sizeof *out);
    int n = 0;
    for (int y = img->height / 3; y < 2 * img->height / 3; ++y)
        for (int x = x0; x < x1; ++x) {
            const float *p = px(img, x, y);
            if (p[3] < 0.5f) continue;
            for (int c = 0; c < 3; ++c) out[c] += p[c];
            n++;
        }
    for (int c = 0; c < 3; ++c) out[c] = n ? out[c] / n : 0;
    out[3] = n;
}

/* The nearer object wins in the middle, each object shows alone at its side, on both paths, and
 * the two paths agree. */
static void test_depth_between_objects(nacre_context *ctx)
{
    two_objects t;
    make_scene(&t, 2);
    nacre_image img[2] = {{0}};
    for (int p = 0; p < 2; ++p) {
        nacre_renderer *r = make(ctx, &t.scene, p ? NACRE_PATH_COMPUTE : NACRE_PATH_FRAGMENT);
        if (!r) continue;
        if (frame(r, NULL, &img[p])) {
            double left[4], mid[4], right[4];
            band(&img[p], SIZE / 8, SIZE / 4, left);
            band(&img[p], SIZE / 2 - 3, SIZE / 2 + 3, mid);
            band(&img[p], 3 * SIZE / 4, 7 * SIZE / 8, right);
            printf("%s: left %.3f %.3f %.3f, middle %.3f %.3f %.3f, right %.3f %.3f %.3f\n", p ? "compute" : "fragment",
                   left[0], left[1], left[2], mid[0], mid[1], mid[2], right[0], right[1], right[2]);
            CHECK_MSG(left[3] > 0 && left[0] > 4 * left[1], "left should be the red object");
            CHECK_MSG(mid[3] > 0 && mid[0] > 4 * mid[1], "the middle should be the red object, in front");
            CHECK_MSG(right[3] > 0 && right[1] > 4 * right[0], "right should be the green object");
            CHECK(rt_count_nonfinite(&img[p]) == 0);
        }
        nacre_renderer_destroy(r);
    }
    if (img[0].rgba && img[1].rgba) {
        nacre_image_diff d;
        CHECK(nacre_image_compare(&img[0], &img[1], &d, NULL) == NACRE_OK);
        printf("fragment vs compute: %.1f dB\n", d.psnr_db);
        CHECK_MSG(d.psnr_db > 40.0, "fragment and compute paths differ: %.1f dB", d.psnr_db);
    }
    nacre_image_free(&img[0]);
    nacre_image_free(&img[1]);
    free_scene(&t);
}

/* A scene of one object is the renderer of that material on that mesh, pixel for pixel. */
static void test_one_object_scene(nacre_context *ctx)
{
    two_objects t;
    make_scene(&t, 1);
    t.obj[0].material = t.mat[1];
    for (int p = 0; p < 2; ++p) {
        nacre_shading_path path = p ? NACRE_PATH_COMPUTE : NACRE_PATH_FRAGMENT;
        nacre_image a = {0}, b = {0};
        nacre_renderer *r = make(ctx, &t.scene, path);
        bool ok = r && frame(r, NULL, &a);
        nacre_renderer_destroy(r);
        ok = ok && rt_render(ctx, t.mat[1], t.mesh[0], SIZE, SIZE, path, NULL, &b, NULL);
        if (ok) {
            size_t n = (size_t)SIZE * SIZE * 4;
            CHECK_MSG(memcmp(a.rgba, b.rgba, n * sizeof *a.rgba) == 0, "%s path: scene of one differs",
                      p ? "compute" : "fragment");
        }
        nacre_image_free(&a);
        nacre_image_free(&b);
    }
    free_scene(&t);
}

static const nacre_pass_stats *object_pass(const nacre_object_stats *o, const char *name)
{
    for (uint32_t i = 0; i < o->pass_count; ++i)
        if (strcmp(o->passes[i].name, name) == 0) return &o->passes[i];
    return NULL;
}

/* Per object: its own targets and passes, only what its material needs; equal variants built
 * once; the JSON carries the objects. */
static void test_stats_and_sharing(nacre_context *ctx)
{
    two_objects t;
    nacre_renderer *r = open_scene(ctx, &t, 3);
    if (!r) return;
    frame(r, NULL, NULL);
    const nacre_stats *s = nacre_renderer_stats(r);
    CHECK(nacre_renderer_object_count(r) == 3 && s->object_count == 3 && s->objects);
    const nacre_object_stats *red = &s->objects[0], *green = &s->objects[1], *copy = &s->objects[2];
    CHECK_STR_CONTAINS(red->name, "red");
    CHECK_MSG(red->target_count == 0 && red->lightmap_size == 0 && red->lightmap_uv[0] == 0,
              "normal-taps object has %u targets", red->target_count);
    CHECK(object_pass(red, "lightmap") == NULL && object_pass(red, "composite") != NULL);
    CHECK(green->lightmap_size == 64 && strcmp(green->lightmap_uv, "uv0") == 0);
    CHECK(object_pass(green, "lightmap") && object_pass(green, "dilate") && object_pass(green, "propagate-1"));
    CHECK(green->target_count >= 2 && strcmp(green->targets[0].name, "lightmap-raster") == 0);
    CHECK(green->lightmap_updates == 1 && copy->lightmap_updates == 1 && s->lightmap_updates == 1);
    /* The copy's variants equal the green one's: every pipeline it uses came from the cache. */
    CHECK(copy->pipeline_count == green->pipeline_count && copy->pipeline_count > 0);
    for (uint32_t i = 0; i < copy->pipeline_count; ++i)
        CHECK_MSG(strstr(copy->pipelines[i], "(cached)") != NULL, "copy built \"%s\"", copy->pipelines[i]);
    /* Totals: the union of what the objects need, each target named after its object. */
    int lm_targets = 0;
    for (uint32_t i = 0; i < s->target_count; ++i)
        if (strstr(s->targets[i].name, "/lightmaps")) lm_targets++;
    CHECK_MSG(lm_targets == 2, "%d light-map arrays in the totals, want 2", lm_targets);
    char path[512];
    rt_scratch(path, sizeof path, "scene-stats.json");
    CHECK(nacre_stats_write_json(s, path, NULL) == NACRE_OK);
    FILE *f = fopen(path, "rb");
    char buf[65536] = {0};
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    if (f) fclose(f);
    CHECK(n > 0);
    CHECK_STR_CONTAINS(buf, "\"objects\": [");
    CHECK_STR_CONTAINS(buf, "\"name\": \"green-copy\"");
    CHECK_STR_CONTAINS(buf, "\"lightmap_uv\": \"uv0\"");
    nacre_renderer_destroy(r);
    free_scene(&t);
}

/* Light maps follow lights for every object, and vertices for the object that moved only. */
static void test_recompute_per_object(nacre_context *ctx)
{
    two_objects t;
    nacre_renderer *r = open_scene(ctx, &t, 3);
    if (!r) return;
    const nacre_stats *s = nacre_renderer_stats(r);
    nacre_frame_desc f = {0};
    /* Without shadows: with them a moved object relights the others too (test_render_shadow). */
    f.light_count = 1;
    f.lights[0] = rt_dir_light(35, 40, 1, 1, 1, 1);
    f.lights[0].shadows = NACRE_SHADOWS_OFF;
    for (int i = 0; i < 3; ++i) {
        f.camera.yaw_deg = 10.0f * (float)i; /* the camera alone recomputes nothing */
        frame(r, &f, NULL);
    }
    CHECK(s->objects[1].lightmap_updates == 1 && s->objects[2].lightmap_updates == 1);
    nacre_error err = {0};
    CHECK(nacre_renderer_update_object_vertices(r, 2, t.mesh[2]->vertices, t.mesh[2]->vertex_count, &err) == NACRE_OK);
    frame(r, &f, NULL);
    CHECK_MSG(s->objects[1].lightmap_updates == 1 && s->objects[2].lightmap_updates == 2,
              "after moving object 2: updates %u and %u", s->objects[1].lightmap_updates, s->objects[2].lightmap_updates);
    f.light_count = 1;
    f.lights[0] = rt_dir_light(-40, 30, 1, 1, 1, 1);
    frame(r, &f, NULL);
    CHECK(s->objects[1].lightmap_updates == 2 && s->objects[2].lightmap_updates == 3);
    CHECK(s->objects[0].lightmap_updates == 0);
    CHECK(nacre_renderer_update_object_vertices(r, 3, t.mesh[2]->vertices, t.mesh[2]->vertex_count, NULL) ==
          NACRE_ERROR_INVALID_ARGUMENT);
    CHECK(nacre_renderer_update_object_vertices(r, 1, t.mesh[2]->vertices, 3, NULL) == NACRE_ERROR_INVALID_ARGUMENT);
    nacre_renderer_destroy(r);
    free_scene(&t);
}

/* A new material on one object changes that object; a bad one changes nothing. */
static void test_set_material(nacre_context *ctx)
{
    two_objects t;
    nacre_renderer *r = open_scene(ctx, &t, 2);
    if (!r) return;
    nacre_image before = {0}, after = {0}, again = {0};
    frame(r, NULL, &before);
    nacre_material *blue = material(3, 0, 0, 1, NACRE_LIGHTING_LIGHTMAP);
    nacre_error err = {0};
    CHECK_MSG(nacre_renderer_set_material(r, 0, blue, &err) == NACRE_OK, "set_material: %s", err.message);
    frame(r, NULL, &after);
    const nacre_stats *s = nacre_renderer_stats(r);
    CHECK(s->objects[0].layer_count == 3 && s->objects[0].lightmap_size == 64);
    if (after.rgba) {
        double left[4];
        band(&after, SIZE / 8, SIZE / 4, left);
        CHECK_MSG(left[2] > 4 * left[0], "object 0 should be blue now: %.3f %.3f %.3f", left[0], left[1], left[2]);
    }
    nacre_material *bad = material(2, 0, 0, 1, NACRE_LIGHTING_LIGHTMAP);
    bad->layers[1].depth_m = NAN;
    CHECK(nacre_renderer_set_material(r, 0, bad, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "depth");
    frame(r, NULL, &again);
    if (after.rgba && again.rgba)
        CHECK_MSG(memcmp(after.rgba, again.rgba, (size_t)SIZE * SIZE * 4 * sizeof(float)) == 0,
                  "a refused material changed the image");
    CHECK(s->objects[0].layer_count == 3);
    nacre_image_free(&before);
    nacre_image_free(&after);
    nacre_image_free(&again);
    nacre_material_destroy(blue);
    nacre_material_destroy(bad);
    nacre_renderer_destroy(r);
    free_scene(&t);
}

/* ---- recording into images the caller owns ---- */

typedef struct owned_target {
    VkImage image[2];
    VkDeviceMemory memory[2];
    VkImageView view[2];
    VkBuffer readback;
    VkDeviceMemory readback_memory;
} owned_target;

static uint32_t memory_type(VkPhysicalDevice pd, uint32_t bits, VkMemoryPropertyFlags want)
{
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(pd, &mp);
    for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if ((bits >> i & 1) && (mp.memoryTypes[i].propertyFlags & want) == want) return i;
    return 0;
}

static bool make_image(VkDevice dev, VkPhysicalDevice pd, VkFormat fmt, VkImageUsageFlags usage, VkImageAspectFlags aspect,
                       VkImage *img, VkDeviceMemory *mem, VkImageView *view)
{
    VkImageCreateInfo ii = {.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO, .imageType = VK_IMAGE_TYPE_2D, .format = fmt,
                            .extent = {SIZE, SIZE, 1}, .mipLevels = 1, .arrayLayers = 1, .samples = VK_SAMPLE_COUNT_1_BIT,
                            .tiling = VK_IMAGE_TILING_OPTIMAL, .usage = usage};
    if (vkCreateImage(dev, &ii, NULL, img) != VK_SUCCESS) return false;
    VkMemoryRequirements mr;
    vkGetImageMemoryRequirements(dev, *img, &mr);
    VkMemoryAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, .allocationSize = mr.size,
                               .memoryTypeIndex = memory_type(pd, mr.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)};
    if (vkAllocateMemory(dev, &ai, NULL, mem) != VK_SUCCESS) return false;
    vkBindImageMemory(dev, *img, *mem, 0);
    VkImageViewCreateInfo vi = {.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO, .image = *img,
                                .viewType = VK_IMAGE_VIEW_TYPE_2D, .format = fmt,
                                .subresourceRange = {aspect, 0, 1, 0, 1}};
    return vkCreateImageView(dev, &vi, NULL, view) == VK_SUCCESS;
}

static void image_barrier(VkCommandBuffer cmd, VkImage img, VkImageAspectFlags aspect, VkImageLayout from,
                          VkImageLayout to, VkPipelineStageFlags2 src, VkAccessFlags2 src_a, VkPipelineStageFlags2 dst,
                          VkAccessFlags2 dst_a)
{
    VkImageMemoryBarrier2 b = {.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2, .srcStageMask = src, .srcAccessMask = src_a,
                               .dstStageMask = dst, .dstAccessMask = dst_a, .oldLayout = from, .newLayout = to,
                               .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                               .image = img, .subresourceRange = {aspect, 0, 1, 0, 1}};
    VkDependencyInfo di = {.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO, .imageMemoryBarrierCount = 1,
                           .pImageMemoryBarriers = &b};
    vkCmdPipelineBarrier2(cmd, &di);
}

/* Frames recorded into an rgba16f image and a depth buffer the test owns, two in flight with
 * a fence each, the lights changing on the way: the last one equals nacre_renderer_render's. */
static void test_record_into_own_images(nacre_context *ctx)
{
    two_objects t;
    make_scene(&t, 2);
    VkDevice dev = nacre_vk_device(ctx);
    VkPhysicalDevice pd = nacre_vk_physical_device(ctx);
    const VkFormat CF = VK_FORMAT_R16G16B16A16_SFLOAT, DF = VK_FORMAT_D32_SFLOAT;
    owned_target o = {0};
    bool ok = make_image(dev, pd, CF, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                         VK_IMAGE_ASPECT_COLOR_BIT, &o.image[0], &o.memory[0], &o.view[0]) &&
              make_image(dev, pd, DF, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, &o.image[1],
                         &o.memory[1], &o.view[1]);
    CHECK_MSG(ok, "could not make the test's own images");
    VkDeviceSize bytes = (VkDeviceSize)SIZE * SIZE * 8;
    VkBufferCreateInfo bi = {.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO, .size = bytes,
                             .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT};
    ok = ok && vkCreateBuffer(dev, &bi, NULL, &o.readback) == VK_SUCCESS;
    if (ok) {
        VkMemoryRequirements mr;
        vkGetBufferMemoryRequirements(dev, o.readback, &mr);
        VkMemoryAllocateInfo ai = {
            .sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, .allocationSize = mr.size,
            .memoryTypeIndex = memory_type(pd, mr.memoryTypeBits,
                                           VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)};
        ok = vkAllocateMemory(dev, &ai, NULL, &o.readback_memory) == VK_SUCCESS;
        if (ok) vkBindBufferMemory(dev, o.readback, o.readback_memory, 0);
    }
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmds[2];
    VkFence fences[2] = {0};
    VkCommandPoolCreateInfo pi = {.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                  .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                  .queueFamilyIndex = nacre_vk_queue_family(ctx)};
    ok = ok && vkCreateCommandPool(dev, &pi, NULL, &pool) == VK_SUCCESS;
    VkCommandBufferAllocateInfo cai = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, .commandPool = pool,
                                       .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY, .commandBufferCount = 2};
    ok = ok && vkAllocateCommandBuffers(dev, &cai, cmds) == VK_SUCCESS;
    for (int i = 0; ok && i < 2; ++i) {
        VkFenceCreateInfo fi = {.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO, .flags = VK_FENCE_CREATE_SIGNALED_BIT};
        ok = vkCreateFence(dev, &fi, NULL, &fences[i]) == VK_SUCCESS;
    }
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    if (ok) {
        nacre_result res = nacre_renderer_create(
            ctx, &(nacre_renderer_desc){.scene = &t.scene, .width = SIZE, .height = SIZE, .frames_in_flight = 2}, &r, &err);
        CHECK_MSG(res == NACRE_OK, "create: %s", err.message);
        ok = res == NACRE_OK;
    }
    nacre_frame_desc f = {0};
    f.light_count = 1;
    nacre_vk_target target = {o.view[0], CF, o.view[1], DF, 0, SIZE, SIZE};
    const int FRAMES = 12;
    for (int i = 0; ok && i < FRAMES; ++i) {
        int k = i % 2;
        if (i == 8) { /* a slider between frames: in place, with a new variant for the application's composite */
            t.mat[1]->specular_strength = t.mat[1]->specular_strength > 0 ? 0.0f : 0.5f; /* NACRE_SC_SPECULAR */
            t.mat[1]->layers[1].depth_m *= 2;
            nacre_result sr = nacre_renderer_set_material(r, 1, t.mat[1], &err);
            CHECK_MSG(sr == NACRE_OK, "set_material between frames: %s", err.message);
        }
        f.lights[0] = rt_dir_light(i < 6 ? 20.0f : 60.0f, 35, 1, 1, 1, 1); /* one light change on the way */
        f.camera.yaw_deg = (float)(FRAMES - 1 - i) * 3.0f;
        vkWaitForFences(dev, 1, &fences[k], VK_TRUE, UINT64_MAX);
        vkResetFences(dev, 1, &fences[k]);
        vkResetCommandBuffer(cmds[k], 0);
        VkCommandBufferBeginInfo cbi = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        vkBeginCommandBuffer(cmds[k], &cbi);
        /* What an application does before drawing: its own images cleared, in attachment layouts. */
        image_barrier(cmds[k], o.image[0], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                      VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                      VK_ACCESS_2_TRANSFER_WRITE_BIT);
        VkClearColorValue cc = {{0, 0, 0, 0}};
        VkImageSubresourceRange cr = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmds[k], o.image[0], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &cc, 1, &cr);
        image_barrier(cmds[k], o.image[0], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        image_barrier(cmds[k], o.image[1], VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                      VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                      VK_ACCESS_2_TRANSFER_WRITE_BIT);
        VkClearDepthStencilValue dc = {1.0f, 0};
        VkImageSubresourceRange dr = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1};
        vkCmdClearDepthStencilImage(cmds[k], o.image[1], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &dc, 1, &dr);
        image_barrier(cmds[k], o.image[1], VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
        nacre_result res = nacre_renderer_record(r, cmds[k], &f, &target, &err);
        CHECK_MSG(res == NACRE_OK, "record frame %d: %s", i, err.message);
        ok = res == NACRE_OK;
        if (i == FRAMES - 1) {
            image_barrier(cmds[k], o.image[0], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                          VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                          VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                          VK_ACCESS_2_TRANSFER_READ_BIT);
            VkBufferImageCopy copy = {.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, .imageExtent = {SIZE, SIZE, 1}};
            vkCmdCopyImageToBuffer(cmds[k], o.image[0], VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, o.readback, 1, &copy);
            VkMemoryBarrier2 mb = {.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER_2, .srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT,
                                   .srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                   .dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT, .dstAccessMask = VK_ACCESS_2_HOST_READ_BIT};
            VkDependencyInfo di = {.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO, .memoryBarrierCount = 1, .pMemoryBarriers = &mb};
            vkCmdPipelineBarrier2(cmds[k], &di);
        }
        vkEndCommandBuffer(cmds[k]);
        VkSubmitInfo si = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO, .commandBufferCount = 1, .pCommandBuffers = &cmds[k]};
        ok = ok && vkQueueSubmit(nacre_vk_queue(ctx), 1, &si, fences[k]) == VK_SUCCESS;
    }
    if (ok) vkWaitForFences(dev, 2, fences, VK_TRUE, UINT64_MAX);
    if (ok) {
        const nacre_stats *s = nacre_renderer_stats(r);
        /* The first frame, the light change at frame 6 and the material at frame 8. */
        CHECK_MSG(s->objects[1].lightmap_updates == 3, "%u light-map updates", s->objects[1].lightmap_updates);
        CHECK_MSG(s->frames + 2 >= (uint32_t)FRAMES, "%u frames timed of %d", s->frames, FRAMES);
        CHECK(nacre_renderer_render(r, &f, NULL) == NACRE_ERROR_INVALID_ARGUMENT);
        nacre_image mine = {0}, ref = {0};
        nacre_renderer *own = make(ctx, &t.scene, NACRE_PATH_FRAGMENT);
        if (own && frame(own, &f, &ref)) {
            void *map = NULL;
            vkMapMemory(dev, o.readback_memory, 0, bytes, 0, &map);
            const uint16_t *h = map;
            size_t n = (size_t)SIZE * SIZE * 4;
            double worst = 0;
            for (size_t i = 0; i < n; ++i) {
                /* half to float */
                uint16_t v = h[i];
                int e = v >> 10 & 31, m = v & 1023;
                double x = e == 0 ? ldexp(m, -24) : ldexp(1024 + m, e - 25);
                if (v & 0x8000) x = -x;
                double d = fabs(x - ref.rgba[i]);
                if (d > worst) worst = d;
            }
            vkUnmapMemory(dev, o.readback_memory);
            printf("recorded vs rendered: largest difference %.3g\n", worst);
            CHECK_MSG(worst <= 1e-3, "recorded frame differs from nacre_renderer_render by %.3g", worst);
        }
        nacre_image_free(&mine);
        nacre_image_free(&ref);
        nacre_renderer_destroy(own);
    }
    nacre_renderer_destroy(r);
    for (int i = 0; i < 2; ++i)
        if (fences[i]) vkDestroyFence(dev, fences[i], NULL);
    if (pool) vkDestroyCommandPool(dev, pool, NULL);
    for (int i = 0; i < 2; ++i) {
        if (o.view[i]) vkDestroyImageView(dev, o.view[i], NULL);
        if (o.image[i]) vkDestroyImage(dev, o.image[i], NULL);
        if (o.memory[i]) vkFreeMemory(dev, o.memory[i], NULL);
    }
    if (o.readback) vkDestroyBuffer(dev, o.readback, NULL);
    if (o.readback_memory) vkFreeMemory(dev, o.readback_memory, NULL);
    free_scene(&t);
}

/* tests/data/scenes/three.json (six objects from three entries, four materials: two sample
 * materials on built-in meshes, a glTF with embedded textures bound by name and through
 * NACRE_materials_layered, and two objects from their glTF PBR values) against its golden
 * image, and its stats: each object has only what its material needs. `--update` rewrites the
 * golden (view it before committing). */
static bool g_update;

static void test_scene_golden(nacre_context *ctx)
{
    nacre_scene *scene = NULL;
    nacre_error err = {0};
    char path[4096], golden[4096];
    snprintf(path, sizeof path, "%s", nt_src("tests/data/scenes/three.json"));
    snprintf(golden, sizeof golden, "%s", nt_src("tests/golden/scene_three.png"));
    if (nacre_scene_load(path, &scene, &err) != NACRE_OK) {
        CHECK_MSG(0, "%s", err.message);
        return;
    }
    CHECK(scene->object_count >= 3);
    nacre_renderer *r = NULL;
    nacre_image got = {0};
    nacre_result res = nacre_renderer_create(ctx, &(nacre_renderer_desc){.scene = scene, .width = 256, .height = 160},
                                             &r, &err);
    if (res == NACRE_OK) res = nacre_renderer_render(r, &scene->frame, &err);
    if (res == NACRE_OK) res = nacre_renderer_read_image(r, &got, &err);
    CHECK_MSG(res == NACRE_OK, "%s", err.message);
    if (res == NACRE_OK) {
        const nacre_stats *s = nacre_renderer_stats(r);
        CHECK(s->object_count == scene->object_count);
        int materials = 0;
        for (uint32_t i = 0; i < s->object_count; ++i) {
            const nacre_object_stats *o = &s->objects[i];
            bool lm = strcmp(o->lighting, "lightmap") == 0;
            bool lm_pass = object_pass(o, "lightmap") != NULL, lm_pipe = false;
            for (uint32_t k = 0; k < o->pipeline_count; ++k) lm_pipe |= strncmp(o->pipelines[k], "lightmap", 8) == 0;
            printf("  %s: %s, %s, %u targets, %u pipelines\n", o->name, o->material, o->lighting, o->target_count,
                   o->pipeline_count);
            CHECK_MSG(lm == lm_pass && lm == lm_pipe && lm == (o->target_count > 0),
                      "%s (%s): light-map passes, pipelines and targets only in lightmap mode", o->name, o->lighting);
            bool seen = false;
            for (uint32_t j = 0; j < i; ++j) seen |= strcmp(s->objects[j].material, o->material) == 0;
            materials += !seen;
        }
        CHECK_MSG(materials >= 2, "%d materials", materials);
        for (uint32_t k = 0; k < s->target_count; ++k) CHECK(strncmp(s->targets[k].name, "gbuffer", 7) != 0);
        CHECK(rt_count_nonfinite(&got) == 0);
        for (size_t i = 0; i < (size_t)got.width * got.height * 4; ++i)
            if ((i & 3) != 3) got.rgba[i] = got.rgba[i] > 0 ? (got.rgba[i] < 1 ? got.rgba[i] : 1) : 0;
        if (g_update) {
            CHECK_MSG(nacre_image_write(golden, &got, &err) == NACRE_OK, "%s", err.message);
            printf("wrote %s\n", golden);
        } else {
            nacre_image want = {0};
            nacre_image_diff d;
            if (nacre_image_read(golden, &want, &err) != NACRE_OK) CHECK_MSG(0, "%s (regenerate with --update)", err.message);
            else if (nacre_image_compare(&got, &want, &d, &err) != NACRE_OK) CHECK_MSG(0, "%s", err.message);
            else {
                printf("scene vs golden: rmse %.5f, max %.4f, %.1f dB\n", d.rmse, d.max_abs, d.psnr_db);
                CHECK_MSG(d.rmse < 0.01 && d.max_abs < 0.08, "scene differs from its golden: rmse %.4f, max %.4f", d.rmse,
                          d.max_abs);
            }
            nacre_image_free(&want);
        }
    }
    nacre_image_free(&got);
    nacre_renderer_destroy(r);
    nacre_scene_destroy(scene);
}

/* Bad descriptions get messages, not crashes. */
static void test_bad_desc(nacre_context *ctx)
{
    two_objects t;
    make_scene(&t, 2);
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    CHECK(nacre_renderer_create(ctx, &(nacre_renderer_desc){.scene = &t.scene, .material = t.mat[0]}, &r, &err) ==
          NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "not both");
    nacre_scene empty = {0};
    CHECK(nacre_renderer_create(ctx, &(nacre_renderer_desc){.scene = &empty}, &r, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "no objects");
    t.mat[1]->layers[1].depth_m = -1;
    CHECK(nacre_renderer_create(ctx, &(nacre_renderer_desc){.scene = &t.scene}, &r, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "object 1 (green)");
    CHECK(r == NULL);
    CHECK(nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = t.mat[0], .mesh = t.mesh[0], .frames_in_flight = 9},
                                &r, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK(nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = t.mat[0], .mesh = t.mesh[0]}, &r, &err) == NACRE_OK);
    nacre_vk_target target = {0};
    CHECK(nacre_renderer_record(r, VK_NULL_HANDLE, NULL, &target, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "frames_in_flight");
    CHECK(nacre_renderer_set_material(r, 5, t.mat[0], &err) == NACRE_ERROR_INVALID_ARGUMENT);
    nacre_renderer_destroy(r);
    free_scene(&t);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "render_scene");
    g_update = argc > 1 && strcmp(argv[1], "--update") == 0;
    nacre_context *ctx = rt_context_create();
    NT_RUN_WITH(test_depth_between_objects, ctx);
    NT_RUN_WITH(test_one_object_scene, ctx);
    NT_RUN_WITH(test_stats_and_sharing, ctx);
    NT_RUN_WITH(test_recompute_per_object, ctx);
    NT_RUN_WITH(test_set_material, ctx);
    NT_RUN_WITH(test_record_into_own_images, ctx);
    NT_RUN_WITH(test_scene_golden, ctx);
    NT_RUN_WITH(test_bad_desc, ctx);
    rt_context_finish(ctx);
    return nt_finish("render_scene");
}
