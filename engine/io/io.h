/* Internal: the C++ island. OpenImageIO and tinygltf behind plain C calls.
 * All return 0 on success, or -1 with a message in err (size errlen). */
#ifndef NACRE_IO_H
#define NACRE_IO_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Header only: size and channel count; fails with OpenImageIO's reason when unreadable. */
int nacre_io_image_info(const char *path, int *width, int *height, int *channels, char *err,
                        size_t errlen);

/* Reads the first subimage as 8-bit RGBA (grey -> rgb, missing alpha -> 255), resized with a
 * good filter to want_w x want_h when those are > 0 and differ. Caller frees *out with free(). */
int nacre_io_image_load_rgba8(const char *path, int want_w, int want_h, uint8_t **out, int *out_w,
                              int *out_h, char *err, size_t errlen);

/* The same two for an encoded image in memory (an embedded glTF image); messages name it
 * "embedded image". */
int nacre_io_image_info_mem(const void *data, size_t size, int *width, int *height, int *channels, char *err,
                            size_t errlen);
int nacre_io_image_load_rgba8_mem(const void *data, size_t size, int want_w, int want_h, uint8_t **out, int *out_w,
                                  int *out_h, char *err, size_t errlen);

/* Reads as float RGBA with no colour conversion (values as stored). */
int nacre_io_image_load_rgbaf(const char *path, float **out, int *out_w, int *out_h, int *channels,
                              char *err, size_t errlen);

/* As above, and *is_float (may be NULL) says whether the file stores floating-point samples
 * (EXR, float TIFF) rather than 8/16-bit integers, which nacre treats as sRGB-encoded. Output is
 * always 4 floats per pixel; *channels is the file's own channel count. */
int nacre_io_image_load_rgbaf_ex(const char *path, float **out, int *out_w, int *out_h,
                                 int *channels, int *is_float, char *err, size_t errlen);

/* Writes float RGBA (linear) atomically: temp file + rename. 8-bit formats get sRGB encoding. */
int nacre_io_image_write_rgbaf(const char *path, int w, int h, const float *rgba, char *err,
                               size_t errlen);

typedef struct nacre_io_mesh {
    float *positions; /* 3 per vertex */
    float *normals;   /* 3 per vertex, or NULL */
    float *uvs;       /* 2 per vertex (UV0) */
    float *uvs1;      /* 2 per vertex (TEXCOORD_1, for light maps), or NULL unless every primitive has it */
    float *tangents;  /* 4 per vertex, or NULL */
    uint32_t vertex_count;
    uint32_t *indices;
    uint32_t index_count;
} nacre_io_mesh;

/* All triangle primitives, node transforms applied, merged into one list. */
int nacre_io_gltf_load(const char *path, nacre_io_mesh *out, char *err, size_t errlen);
void nacre_io_mesh_free(nacre_io_mesh *m);

#ifdef __cplusplus
}
#endif
#endif
