/* `nacre view`: the failure macros of the files that call Vulkan themselves (swapchain.c,
 * tone_pass.c): a message and a result code into a nacre_error, returned. */
#ifndef NACRE_VIEW_VK_FAIL_H
#define NACRE_VIEW_VK_FAIL_H

#include <stdio.h>

#define FAIL(err, rc, ...) (snprintf((err)->message, sizeof (err)->message, __VA_ARGS__), (err)->code = (rc))
#define VKF(err, call)                                                                  \
    do {                                                                                \
        VkResult vr_ = (call);                                                          \
        if (vr_ != VK_SUCCESS) return FAIL(err, NACRE_ERROR_VULKAN, "%s failed (VkResult %d)", #call, (int)vr_); \
    } while (0)

#endif
