/* The bilinear fetch-rate probe (nacre/bench.h). Self-contained: its own descriptor layout,
 * pipelines and images, made and destroyed in one call, so it shares nothing with renderers. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "nacre/bench.h"

#include "spv_peak.h" /* the peak modules of shaders/programs.def */

enum { PEAK_LAYERS = 4, FETCH_LO = 16, FETCH_HI = 64, VARIANTS = 2, PATTERNS = NACRE_PEAK_PATTERN_COUNT };

typedef struct peak_state {
    VkDescriptorSetLayout set_layout;
    VkPipelineLayout layout;
    VkShaderModule vert, frag[PATTERNS][VARIANTS], comp[PATTERNS][VARIANTS];
    VkPipeline gfx[PATTERNS][VARIANTS], cs[PATTERNS][VARIANTS];
    nacre_gpu_image tex[NACRE_PEAK_FORMAT_COUNT], out;
    VkImageView plain_view[NACRE_PEAK_FORMAT_COUNT]; /* layer 0 of tex as a 2D texture */
    VkSampler sampler;
    VkDescriptorPool pool;
    VkDescriptorSet set[PATTERNS][NACRE_PEAK_FORMAT_COUNT];
    VkQueryPool queries;
} peak_state;

/* The probe's modules by pattern and fetch count (16, 64). */
typedef struct spv {
    const uint32_t *code;
    size_t size;
} spv;
#define SPV(name) {name, sizeof name}
static const spv FRAG_SPV[PATTERNS][VARIANTS] = {
    {SPV(nacre_spv_peak_plain_frag), SPV(nacre_spv_peak_plain_hi_frag)},
    {SPV(nacre_spv_peak_frag), SPV(nacre_spv_peak_hi_frag)}};
static const spv COMP_SPV[PATTERNS][VARIANTS] = {
    {SPV(nacre_spv_peak_plain_comp), SPV(nacre_spv_peak_plain_hi_comp)},
    {SPV(nacre_spv_peak_comp), SPV(nacre_spv_peak_hi_comp)}};
#undef SPV

const char *nacre_peak_stage_name(nacre_peak_stage s)
{
    return s == NACRE_PEAK_COMPUTE ? "compute" : s == NACRE_PEAK_FRAGMENT ? "fragment" : "?";
}

const char *nacre_peak_format_name(nacre_peak_format f)
{
    return f == NACRE_PEAK_RGBA8_SRGB ? "rgba8-srgb" : f == NACRE_PEAK_RGBA16F ? "rgba16f" : "?";
}

const char *nacre_peak_pattern_name(nacre_peak_pattern p)
{
    return p == NACRE_PEAK_PLAIN ? "plain-2d" : p == NACRE_PEAK_SPIRAL ? "array-spiral" : "?";
}

static nacre_result module(nacre_context *ctx, const uint32_t *code, size_t size, VkShaderModule *out, nacre_error *err)
{
    VkShaderModuleCreateInfo mi = {.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, .codeSize = size, .pCode = code};
    VK_TRY(err, vkCreateShaderModule(ctx->device, &mi, NULL, out));
    return NACRE_OK;
}

static nacre_result make_layouts(nacre_context *ctx, peak_state *p, nacre_error *err)
{
    VkDescriptorSetLayoutBinding b[2] = {
        {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT, NULL},
        {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, VK_SHADER_STAGE_COMPUTE_BIT, NULL}};
    VkDescriptorSetLayoutCreateInfo li = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO,
                                          .bindingCount = 2, .pBindings = b};
    VK_TRY(err, vkCreateDescriptorSetLayout(ctx->device, &li, NULL, &p->set_layout));
    VkPushConstantRange pcr = {VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT, 0, 16};
    VkPipelineLayoutCreateInfo pli = {.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, .setLayoutCount = 1,
                                      .pSetLayouts = &p->set_layout, .pushConstantRangeCount = 1,
                                      .pPushConstantRanges = &pcr};
    VK_TRY(err, vkCreatePipelineLayout(ctx->device, &pli, NULL, &p->layout));
    return NACRE_OK;
}

static nacre_result make_gfx(nacre_context *ctx, peak_state *p, VkShaderModule frag, VkPipeline *out, nacre_error *err)
{
    VkFormat fmt = VK_FORMAT_R16G16B16A16_SFLOAT;
    nacre_graphics_desc d = {.vs = p->vert, .fs = frag, .cull = VK_CULL_MODE_NONE, .color_count = 1,
                             .color_formats = &fmt, .layout = p->layout};
    return nacre_graphics_pipeline(ctx, &d, out, err);
}

static nacre_result make_pipelines(nacre_context *ctx, peak_state *p, nacre_error *err)
{
    nacre_result r;
    if ((r = module(ctx, nacre_spv_peak_vert, sizeof nacre_spv_peak_vert, &p->vert, err))) return r;
    for (int pt = 0; pt < PATTERNS; ++pt)
        for (int v = 0; v < VARIANTS; ++v) {
            if ((r = module(ctx, FRAG_SPV[pt][v].code, FRAG_SPV[pt][v].size, &p->frag[pt][v], err))) return r;
            if ((r = module(ctx, COMP_SPV[pt][v].code, COMP_SPV[pt][v].size, &p->comp[pt][v], err))) return r;
            VkComputePipelineCreateInfo ci = {
                .sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO,
                .stage = {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
                          .stage = VK_SHADER_STAGE_COMPUTE_BIT, .module = p->comp[pt][v], .pName = "main"},
                .layout = p->layout};
            VK_TRY(err, vkCreateComputePipelines(ctx->device, VK_NULL_HANDLE, 1, &ci, NULL, &p->cs[pt][v]));
            if ((r = make_gfx(ctx, p, p->frag[pt][v], &p->gfx[pt][v], err))) return r;
        }
    return NACRE_OK;
}

/* IEEE half from a float in [0, 1) (no rounding subtleties needed for noise). */
static uint16_t half_of(float f)
{
    if (f <= 0) return 0;
    uint32_t bits;
    memcpy(&bits, &f, sizeof bits);
    int32_t exp = (int32_t)((bits >> 23) & 0xff) - 127 + 15;
    if (exp <= 0) return 0;
    return (uint16_t)(((uint32_t)exp << 10) | ((bits >> 13) & 0x3ff));
}

/* Noise textures: contents do not change a filter's speed, but constant ones could be
 * compressed by a GPU, so each texel differs. */
static nacre_result make_textures(nacre_context *ctx, peak_state *p, uint32_t size, nacre_error *err)
{
    static const VkFormat formats[NACRE_PEAK_FORMAT_COUNT] = {VK_FORMAT_R8G8B8A8_SRGB, VK_FORMAT_R16G16B16A16_SFLOAT};
    static const size_t texel[NACRE_PEAK_FORMAT_COUNT] = {4, 8};
    size_t n = (size_t)size * size * PEAK_LAYERS * 4;
    uint8_t *data = malloc(n * 2);
    if (!data) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    nacre_result r = NACRE_OK;
    for (int f = 0; f < NACRE_PEAK_FORMAT_COUNT && r == NACRE_OK; ++f) {
        uint32_t seed = 12345u + (uint32_t)f;
        for (size_t i = 0; i < n; ++i) {
            seed = seed * 1664525u + 1013904223u; /* LCG: reproducible, no global state */
            uint8_t b = (uint8_t)(seed >> 24);
            if (f == NACRE_PEAK_RGBA8_SRGB) data[i] = b;
            else {
                uint16_t h = half_of((float)b / 256.0f);
                memcpy(data + 2 * i, &h, 2);
            }
        }
        r = nacre_image_create(ctx, size, size, PEAK_LAYERS, 1, formats[f],
                               VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, true, &p->tex[f], err);
        if (r == NACRE_OK) r = nacre_image_upload_layers(ctx, &p->tex[f], data, texel[f], NULL, err);
        if (r == NACRE_OK) r = nacre_image_view_create(ctx, &p->tex[f], VK_IMAGE_VIEW_TYPE_2D, 0, 1, &p->plain_view[f], err);
    }
    free(data);
    return r;
}

static nacre_result make_descriptors(nacre_context *ctx, peak_state *p, nacre_error *err)
{
    VkSamplerCreateInfo si = {.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO, .magFilter = VK_FILTER_LINEAR,
                              .minFilter = VK_FILTER_LINEAR, .mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR,
                              .addressModeU = VK_SAMPLER_ADDRESS_MODE_REPEAT, .addressModeV = VK_SAMPLER_ADDRESS_MODE_REPEAT,
                              .addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT, .maxLod = VK_LOD_CLAMP_NONE};
    VK_TRY(err, vkCreateSampler(ctx->device, &si, NULL, &p->sampler));
    enum { SETS = PATTERNS * NACRE_PEAK_FORMAT_COUNT };
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, SETS},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, SETS}};
    VkDescriptorPoolCreateInfo pi = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
                                     .maxSets = SETS, .poolSizeCount = 2, .pPoolSizes = sizes};
    VK_TRY(err, vkCreateDescriptorPool(ctx->device, &pi, NULL, &p->pool));
    VkDescriptorSetLayout layouts[SETS];
    for (int i = 0; i < SETS; ++i) layouts[i] = p->set_layout;
    VkDescriptorSetAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, .descriptorPool = p->pool,
                                      .descriptorSetCount = SETS, .pSetLayouts = layouts};
    VK_TRY(err, vkAllocateDescriptorSets(ctx->device, &ai, &p->set[0][0]));
    for (int pt = 0; pt < PATTERNS; ++pt)
        for (int f = 0; f < NACRE_PEAK_FORMAT_COUNT; ++f) {
            /* The plain pattern reads layer 0 of the same noise as a 2D texture. */
            VkImageView view = pt == NACRE_PEAK_PLAIN ? p->plain_view[f] : p->tex[f].view;
            VkDescriptorImageInfo tex = {p->sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
            VkDescriptorImageInfo out = {VK_NULL_HANDLE, p->out.view, VK_IMAGE_LAYOUT_GENERAL};
            VkWriteDescriptorSet w[2] = {
                {.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = p->set[pt][f], .dstBinding = 0,
                 .descriptorCount = 1, .descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, .pImageInfo = &tex},
                {.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = p->set[pt][f], .dstBinding = 1,
                 .descriptorCount = 1, .descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, .pImageInfo = &out}};
            vkUpdateDescriptorSets(ctx->device, 2, w, 0, NULL);
        }
    return NACRE_OK;
}

static void record_pass(peak_state *p, VkCommandBuffer cmd, int pt, nacre_peak_stage stage, int f, int v, uint32_t size)
{
    const VkPipelineStageFlags2 ALL = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    const VkAccessFlags2 RW = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
    float push[4] = {1.0f / (float)size, 1.0f / (float)size, PEAK_LAYERS, 0};
    /* Each pass writes the same output: order it after the previous one (and its timestamp). */
    nacre_barrier_memory(cmd, ALL, RW, ALL, RW);
    if (stage == NACRE_PEAK_COMPUTE) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p->cs[pt][v]);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p->layout, 0, 1, &p->set[pt][f], 0, NULL);
        vkCmdPushConstants(cmd, p->layout, VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, push);
        vkCmdDispatch(cmd, (size + 7) / 8, (size + 7) / 8, 1);
    } else {
        VkRenderingAttachmentInfo att = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO, .imageView = p->out.view,
                                         .imageLayout = VK_IMAGE_LAYOUT_GENERAL,
                                         .loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                                         .storeOp = VK_ATTACHMENT_STORE_OP_STORE};
        VkRenderingInfo ri = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO, .renderArea = {{0, 0}, {size, size}},
                              .layerCount = 1, .colorAttachmentCount = 1, .pColorAttachments = &att};
        vkCmdBeginRendering(cmd, &ri);
        VkViewport vp = {0, 0, (float)size, (float)size, 0, 1};
        VkRect2D sc = {{0, 0}, {size, size}};
        vkCmdSetViewport(cmd, 0, 1, &vp);
        vkCmdSetScissor(cmd, 0, 1, &sc);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p->gfx[pt][v]);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p->layout, 0, 1, &p->set[pt][f], 0, NULL);
        vkCmdPushConstants(cmd, p->layout, VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, push);
        vkCmdDraw(cmd, 3, 1, 0, 0);
        vkCmdEndRendering(cmd);
    }
    nacre_barrier_memory(cmd, ALL, RW, ALL, RW);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Passes per round: pattern x stage x format x variant; round 0 is the unmeasured warm-up. */
enum { PASSES = PATTERNS * NACRE_PEAK_STAGE_COUNT * NACRE_PEAK_FORMAT_COUNT * VARIANTS, MAX_REPEATS = 64 };

static uint32_t pass_index(uint32_t round, int pt, int s, int f, int v)
{
    return round * PASSES + (uint32_t)(((pt * NACRE_PEAK_STAGE_COUNT + s) * NACRE_PEAK_FORMAT_COUNT + f) * VARIANTS + v);
}

static nacre_result run(nacre_context *ctx, peak_state *p, uint32_t size, int repeats, nacre_peak_result *out,
                        nacre_error *err)
{
    uint32_t rounds = (uint32_t)repeats + 1, queries = rounds * PASSES * 2;
    VkQueryPoolCreateInfo qi = {.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO, .queryType = VK_QUERY_TYPE_TIMESTAMP,
                                .queryCount = queries};
    VK_TRY(err, vkCreateQueryPool(ctx->device, &qi, NULL, &p->queries));
    VkCommandBuffer cmd;
    nacre_result r = nacre_cmd_begin(ctx, &cmd, err);
    if (r != NACRE_OK) return r;
    vkCmdResetQueryPool(cmd, p->queries, 0, queries);
    nacre_barrier_image(cmd, p->out.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                        VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                        VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, 0, 1);
    uint32_t q = 0;
    for (uint32_t round = 0; round < rounds; ++round)
        for (int pt = 0; pt < PATTERNS; ++pt)
            for (int s = 0; s < NACRE_PEAK_STAGE_COUNT; ++s)
                for (int f = 0; f < NACRE_PEAK_FORMAT_COUNT; ++f)
                    for (int v = 0; v < VARIANTS; ++v) {
                        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, p->queries, q++);
                        record_pass(p, cmd, pt, (nacre_peak_stage)s, f, v, size);
                        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, p->queries, q++);
                    }
    if ((r = nacre_cmd_submit_wait(ctx, cmd, err)) != NACRE_OK) return r;
    uint64_t *ts = malloc(sizeof *ts * queries);
    if (!ts) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    VkResult vr = vkGetQueryPoolResults(ctx->device, p->queries, 0, queries, sizeof *ts * queries, ts, sizeof *ts,
                                        VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
    if (vr != VK_SUCCESS) {
        free(ts);
        return NACRE_ERR(err, NACRE_ERROR_VULKAN, "vkGetQueryPoolResults failed: %s", nacre_vk_result_name(vr));
    }
    double pixels = (double)size * size, period_ms = ctx->timestamp_period_ns * 1e-6;
    double ms[VARIANTS][MAX_REPEATS];
    enum { RATES = PATTERNS * NACRE_PEAK_STAGE_COUNT * NACRE_PEAK_FORMAT_COUNT };
    for (int i = 0; i < RATES; ++i) {
        const int pt = i / (NACRE_PEAK_STAGE_COUNT * NACRE_PEAK_FORMAT_COUNT);
        const int s = i / NACRE_PEAK_FORMAT_COUNT % NACRE_PEAK_STAGE_COUNT, f = i % NACRE_PEAK_FORMAT_COUNT;
        for (int v = 0; v < VARIANTS; ++v)
            for (int rep = 0; rep < repeats; ++rep) {
                uint32_t pass = pass_index((uint32_t)rep + 1, pt, s, f, v);
                ms[v][rep] = (double)(ts[2 * pass + 1] - ts[2 * pass]) * period_ms;
            }
        nacre_peak_rate *pr = &out->rate[pt][s][f];
        pr->fetches_lo = pixels * FETCH_LO;
        pr->fetches_hi = pixels * FETCH_HI;
        /* The slope of each round's pair (run back to back, so they see the same load on
         * the machine), then the median over rounds; a pair whose difference noise has
         * swamped falls back to the plain rate of its long pass (a lower bound). */
        double slope[MAX_REPEATS];
        for (int rep = 0; rep < repeats; ++rep) {
            double dt = ms[1][rep] - ms[0][rep];
            slope[rep] = dt > 0.05 * ms[1][rep] ? (pr->fetches_hi - pr->fetches_lo) / (dt * 1e-3)
                                                : pr->fetches_hi / (ms[1][rep] * 1e-3);
        }
        pr->fetches_per_s = median(slope, repeats);
        pr->ms_lo = median(ms[0], repeats);
        pr->ms_hi = median(ms[1], repeats);
    }
    free(ts);
    return NACRE_OK;
}

static void destroy(nacre_context *ctx, peak_state *p)
{
    VkDevice d = ctx->device;
    vkDeviceWaitIdle(d);
    if (p->queries) vkDestroyQueryPool(d, p->queries, NULL);
    if (p->pool) vkDestroyDescriptorPool(d, p->pool, NULL);
    if (p->sampler) vkDestroySampler(d, p->sampler, NULL);
    for (int f = 0; f < NACRE_PEAK_FORMAT_COUNT; ++f) {
        if (p->plain_view[f]) vkDestroyImageView(d, p->plain_view[f], NULL);
        nacre_gpu_image_destroy(ctx, &p->tex[f]);
    }
    nacre_gpu_image_destroy(ctx, &p->out);
    for (int pt = 0; pt < PATTERNS; ++pt)
        for (int v = 0; v < VARIANTS; ++v) {
            if (p->gfx[pt][v]) vkDestroyPipeline(d, p->gfx[pt][v], NULL);
            if (p->cs[pt][v]) vkDestroyPipeline(d, p->cs[pt][v], NULL);
            if (p->frag[pt][v]) vkDestroyShaderModule(d, p->frag[pt][v], NULL);
            if (p->comp[pt][v]) vkDestroyShaderModule(d, p->comp[pt][v], NULL);
        }
    if (p->vert) vkDestroyShaderModule(d, p->vert, NULL);
    if (p->layout) vkDestroyPipelineLayout(d, p->layout, NULL);
    if (p->set_layout) vkDestroyDescriptorSetLayout(d, p->set_layout, NULL);
}

nacre_result nacre_peak_measure(nacre_context *ctx, const nacre_peak_desc *desc, nacre_peak_result *out,
                                nacre_error *err)
{
    if (!ctx || !out) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_peak_measure needs a context and a result");
    nacre_peak_desc d = desc ? *desc : (nacre_peak_desc){0};
    int size = d.size > 0 ? d.size : 512, repeats = d.repeats > 0 ? d.repeats : 9;
    if (size > 8192) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "probe size %d is larger than 8192", size);
    if (repeats > MAX_REPEATS) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "repeats %d > %d", repeats, MAX_REPEATS);
    memset(out, 0, sizeof *out);
    snprintf(out->device, sizeof out->device, "%s", ctx->props.deviceName);
    out->size = size, out->repeats = repeats;
    peak_state p;
    memset(&p, 0, sizeof p);
    nacre_result r;
    if ((r = make_layouts(ctx, &p, err))) goto done;
    if ((r = make_pipelines(ctx, &p, err))) goto done;
    if ((r = make_textures(ctx, &p, (uint32_t)size, err))) goto done;
    if ((r = nacre_image_create(ctx, (uint32_t)size, (uint32_t)size, 1, 1, VK_FORMAT_R16G16B16A16_SFLOAT,
                                VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, false, &p.out, err)))
        goto done;
    if ((r = make_descriptors(ctx, &p, err))) goto done;
    r = run(ctx, &p, (uint32_t)size, repeats, out, err);
done:
    destroy(ctx, &p);
    return r;
}
