/* The environment's specular images (docs/lookdev.md, "Environment specular"): the prefiltered
 * radiance and the split-sum table, both computed on the CPU (engine/image/image_env_spec.c) and
 * uploaded here on the first frame that names a new map. A renderer whose frames never have one
 * makes neither image nor their sampler, and its pipelines compile the term out. */
#include <stdlib.h>
#include <string.h>

#include "renderer.h"

static const VkFormat ENV_FORMAT = VK_FORMAT_R32G32B32A32_SFLOAT;

/* The radiance map with its levels (level 0 and the packed levels 1..) into `img`. */
static nacre_result upload_radiance(nacre_renderer *r, const nacre_env_specular *e, nacre_gpu_image *img,
                                    nacre_error *err)
{
    const VkImageUsageFlags use = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    nacre_result res = nacre_image_create(r->ctx, (uint32_t)e->width, (uint32_t)e->height, 1, (uint32_t)e->levels,
                                          ENV_FORMAT, use, false, img, err);
    if (res != NACRE_OK) return res;
    size_t bytes = 0;
    for (int l = 1; l < e->levels; ++l) bytes += (size_t)(e->width >> l) * (size_t)(e->height >> l) * 4 * sizeof(float);
    uint8_t *mips = malloc(bytes ? bytes : 1);
    if (!mips) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for the environment's levels");
    size_t at = 0;
    for (int l = 1; l < e->levels; ++l) {
        size_t n = (size_t)(e->width >> l) * (size_t)(e->height >> l) * 4 * sizeof(float);
        memcpy(mips + at, e->rgba[l], n);
        at += n;
    }
    const uint8_t *const levels[1] = {mips};
    res = nacre_image_upload_layers(r->ctx, img, (const uint8_t *)e->rgba[0], 4 * sizeof(float), levels, err);
    free(mips);
    return res;
}

/* The table and the sampler, once per renderer: they do not depend on the map. */
static nacre_result make_table(nacre_renderer *r, nacre_error *err)
{
    VkSamplerCreateInfo si = {.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO, .magFilter = VK_FILTER_LINEAR,
                              .minFilter = VK_FILTER_LINEAR, .mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR,
                              .addressModeU = VK_SAMPLER_ADDRESS_MODE_REPEAT, /* the equirectangular seam */
                              .addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                              .addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, .maxLod = VK_LOD_CLAMP_NONE};
    VK_TRY(err, vkCreateSampler(r->ctx->device, &si, NULL, &r->env_sampler));
    float *table = malloc((size_t)NACRE_ENV_DFG * NACRE_ENV_DFG * 4 * sizeof(float));
    if (!table) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for the split-sum table");
    nacre_env_dfg_table(table);
    nacre_result res = nacre_image_create(r->ctx, NACRE_ENV_DFG, NACRE_ENV_DFG, 1, 1, ENV_FORMAT,
                                          VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, false, &r->env_dfg,
                                          err);
    if (res == NACRE_OK)
        res = nacre_image_upload_layers(r->ctx, &r->env_dfg, (const uint8_t *)table, 4 * sizeof(float), NULL, err);
    free(table);
    if (res == NACRE_OK) nacre_stats_add_target(&r->stats, "env-dfg", &r->env_dfg, "rgba32f");
    return res;
}

nacre_result nacre_env_prepare(nacre_renderer *r, const nacre_frame_desc *frame, nacre_error *err)
{
    const nacre_env_specular *e = frame ? frame->env_specular : NULL;
    r->env_on = e != NULL;
    r->stats.environment_specular = r->env_on;
    if (!e || e->id == r->env_id) return NACRE_OK;
    if (e->levels != NACRE_ENV_LEVELS || e->width != NACRE_ENV_WIDTH || e->height != NACRE_ENV_WIDTH / 2 || !e->rgba[0])
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "nacre_frame_desc.env_specular is not a map nacre_env_specular_make made (%dx%d, %d levels)",
                         e->width, e->height, e->levels);
    nacre_result res;
    if (!r->env_dfg.image && (res = make_table(r, err)) != NACRE_OK) return res;
    nacre_gpu_image img = {0};
    if ((res = upload_radiance(r, e, &img, err)) != NACRE_OK) {
        nacre_gpu_image_destroy(r->ctx, &img);
        return res;
    }
    /* Descriptor sets may not change while a frame that reads them is in flight. */
    nacre_queue_wait_idle(r->ctx);
    bool first = !r->env_radiance.image;
    nacre_gpu_image_destroy(r->ctx, &r->env_radiance);
    r->env_radiance = img;
    r->env_id = e->id;
    if (first) nacre_stats_add_target(&r->stats, "env-radiance", &r->env_radiance, "rgba32f");
    for (uint32_t i = 0; i < r->object_count; ++i) nacre_object_write_sets(r, &r->objects[i]);
    r->stats.target_bytes = 0;
    for (uint32_t i = 0; i < r->stats.target_count; ++i) r->stats.target_bytes += r->stats.targets[i].bytes;
    return NACRE_OK;
}

void nacre_env_destroy(nacre_renderer *r)
{
    nacre_gpu_image_destroy(r->ctx, &r->env_radiance);
    nacre_gpu_image_destroy(r->ctx, &r->env_dfg);
    if (r->env_sampler) vkDestroySampler(r->ctx->device, r->env_sampler, NULL);
    r->env_sampler = VK_NULL_HANDLE;
}
