/* nacre/result.h - result codes and the error record every fallible call fills.
 *
 * Run-time failures return a nacre_result and, when the caller passes a nacre_error, a message
 * it can print. The engine never prints or exits on its own. For material files the message is
 * "file:line:col: what is wrong".
 */
#ifndef NACRE_RESULT_H
#define NACRE_RESULT_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum nacre_result {
    NACRE_OK = 0,
    NACRE_ERROR_INVALID_ARGUMENT = -1, /* bad value passed by the caller */
    NACRE_ERROR_PARSE = -2,            /* material file syntax, key, type or range error */
    NACRE_ERROR_IO = -3,               /* a file could not be read or written */
    NACRE_ERROR_VULKAN = -4,           /* a Vulkan call failed */
    NACRE_ERROR_NO_DEVICE = -5,        /* no Vulkan device, or none matched --device */
    NACRE_ERROR_OUT_OF_MEMORY = -6,
    NACRE_ERROR_UNSUPPORTED = -7,      /* the device lacks something required */
    NACRE_ERROR_MESH = -8              /* a mesh file is unusable (no UV0, no triangles, ...) */
} nacre_result;

#define NACRE_ERROR_MESSAGE_MAX 1024

typedef struct nacre_error {
    nacre_result code;
    char message[NACRE_ERROR_MESSAGE_MAX];
    const char *src_file; /* engine source location that raised it, for bug reports */
    int src_line;
} nacre_error;

const char *nacre_result_name(nacre_result r);

#ifdef __cplusplus
}
#endif
#endif
