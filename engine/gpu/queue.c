/* The context's queue and one-shot command pool shared by threads (nacre/vulkan.h, "Threads"):
 * Vulkan wants every vkQueueSubmit, vkQueueWaitIdle and vkQueuePresentKHR on a queue, and all
 * recording from a command pool, externally synchronized. The viewer builds a renderer on a
 * worker thread while its main thread draws and presents on the same queue. */
#include "internal.h"

void nacre_queue_locks_init(nacre_context *ctx)
{
    pthread_mutex_init(&ctx->queue_lock, NULL);
    pthread_mutex_init(&ctx->oneshot_lock, NULL);
    pthread_mutex_init(&ctx->pipeline_lock, NULL);
}

void nacre_queue_finish(nacre_context *ctx)
{
    if (ctx->device && ctx->oneshot_fence) vkDestroyFence(ctx->device, ctx->oneshot_fence, NULL);
    ctx->oneshot_fence = VK_NULL_HANDLE;
    pthread_mutex_destroy(&ctx->queue_lock);
    pthread_mutex_destroy(&ctx->oneshot_lock);
    pthread_mutex_destroy(&ctx->pipeline_lock);
}

void nacre_context_queue_lock(nacre_context *ctx) { pthread_mutex_lock(&ctx->queue_lock); }
void nacre_context_queue_unlock(nacre_context *ctx) { pthread_mutex_unlock(&ctx->queue_lock); }

VkResult nacre_queue_submit(nacre_context *ctx, uint32_t count, const VkSubmitInfo *si, VkFence fence)
{
    pthread_mutex_lock(&ctx->queue_lock);
    VkResult r = vkQueueSubmit(ctx->queue, count, si, fence);
    pthread_mutex_unlock(&ctx->queue_lock);
    return r;
}

VkResult nacre_queue_wait_idle(nacre_context *ctx)
{
    pthread_mutex_lock(&ctx->queue_lock);
    VkResult r = vkQueueWaitIdle(ctx->queue);
    pthread_mutex_unlock(&ctx->queue_lock);
    return r;
}

/* One-shot commands hold the pool from begin to the end of the wait: the pool is recorded from. */
nacre_result nacre_cmd_begin(nacre_context *ctx, VkCommandBuffer *out, nacre_error *err)
{
    pthread_mutex_lock(&ctx->oneshot_lock);
    VkResult vr = VK_SUCCESS;
    if (!ctx->oneshot_fence) {
        VkFenceCreateInfo fi = {.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        vr = vkCreateFence(ctx->device, &fi, NULL, &ctx->oneshot_fence);
    }
    VkCommandBufferAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                      .commandPool = ctx->cmd_pool, .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                      .commandBufferCount = 1};
    *out = VK_NULL_HANDLE;
    if (vr == VK_SUCCESS) vr = vkAllocateCommandBuffers(ctx->device, &ai, out);
    VkCommandBufferBeginInfo bi = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                   .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    if (vr == VK_SUCCESS) vr = vkBeginCommandBuffer(*out, &bi);
    if (vr == VK_SUCCESS) return NACRE_OK;
    if (*out) vkFreeCommandBuffers(ctx->device, ctx->cmd_pool, 1, out);
    pthread_mutex_unlock(&ctx->oneshot_lock);
    return NACRE_ERR(err, vr == VK_ERROR_OUT_OF_DEVICE_MEMORY || vr == VK_ERROR_OUT_OF_HOST_MEMORY
                              ? NACRE_ERROR_OUT_OF_MEMORY : NACRE_ERROR_VULKAN,
                     "starting a one-shot command buffer failed: %s", nacre_vk_result_name(vr));
}

/* Waits on a fence, not the queue: the queue stays free for the other threads meanwhile. */
nacre_result nacre_cmd_submit_wait(nacre_context *ctx, VkCommandBuffer cmd, nacre_error *err)
{
    nacre_result r = NACRE_OK;
    VkResult vr = vkEndCommandBuffer(cmd);
    if (vr == VK_SUCCESS) vr = vkResetFences(ctx->device, 1, &ctx->oneshot_fence);
    if (vr == VK_SUCCESS) {
        VkSubmitInfo si = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO, .commandBufferCount = 1, .pCommandBuffers = &cmd};
        vr = nacre_queue_submit(ctx, 1, &si, ctx->oneshot_fence);
        if (vr == VK_SUCCESS) vr = vkWaitForFences(ctx->device, 1, &ctx->oneshot_fence, VK_TRUE, UINT64_MAX);
    }
    if (vr != VK_SUCCESS) r = NACRE_ERR(err, NACRE_ERROR_VULKAN, "submit failed: %s", nacre_vk_result_name(vr));
    vkFreeCommandBuffers(ctx->device, ctx->cmd_pool, 1, &cmd);
    pthread_mutex_unlock(&ctx->oneshot_lock);
    return r;
}
