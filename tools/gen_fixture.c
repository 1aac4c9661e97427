/* Writes tests/data/fixture.gltf: a torus with positions, normals and UV0 but no tangents (so
 * the loader must generate them), in one embedded base64 buffer, under a two-node hierarchy
 * (translation on the parent; rotation and scale on the child) so node transforms are
 * exercised. u runs around the ring and v around the tube, so the metres per UV unit along u
 * vary with the distance from the axis: the UV density is not uniform.
 *
 * The mesh is authored at twice its final size with its axis along +Z; the child node halves it
 * and turns the axis to +Y, the parent lifts it by 0.02 m. Final shape: ring radius 0.06 m,
 * tube radius 0.025 m, centred at (0, 0.02, 0), axis +Y.
 *
 * usage: gen_fixture OUT.gltf */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
enum { SEG_U = 32, SEG_V = 16, NV = (SEG_U + 1) * (SEG_V + 1), NI = SEG_U * SEG_V * 6 };
static const double RING = 0.12, TUBE = 0.05; /* authored; the node scale halves them */

static void put_f32(uint8_t *p, float f) { memcpy(p, &f, 4); } /* glTF is little-endian, so are we */

static void base64(FILE *f, const uint8_t *d, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)d[i] << 16 | (i + 1 < n ? (uint32_t)d[i + 1] << 8 : 0) |
                     (i + 2 < n ? d[i + 2] : 0);
        fputc(tab[v >> 18 & 63], f);
        fputc(tab[v >> 12 & 63], f);
        fputc(i + 1 < n ? tab[v >> 6 & 63] : '=', f);
        fputc(i + 2 < n ? tab[v & 63] : '=', f);
    }
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s OUT.gltf\n", argv[0]);
        return 2;
    }
    const size_t pos_off = 0, nrm_off = NV * 12, uv_off = 2 * NV * 12, idx_off = uv_off + NV * 8;
    const size_t total = idx_off + NI * 2;
    uint8_t *buf = calloc(1, total);
    if (!buf) return 1;
    float mn[3] = {INFINITY, INFINITY, INFINITY}, mx[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int j = 0; j <= SEG_V; j++)
        for (int i = 0; i <= SEG_U; i++) {
            int k = j * (SEG_U + 1) + i;
            double u = (double)i / SEG_U, v = (double)j / SEG_V;
            double ph = 2 * PI * u, ps = 2 * PI * v;
            double n[3] = {cos(ps) * cos(ph), cos(ps) * sin(ph), sin(ps)};
            double rho = RING + TUBE * cos(ps);
            float p[3] = {(float)(rho * cos(ph)), (float)(rho * sin(ph)), (float)(TUBE * sin(ps))};
            for (int c = 0; c < 3; c++) {
                put_f32(buf + pos_off + (size_t)k * 12 + (size_t)c * 4, p[c]);
                put_f32(buf + nrm_off + (size_t)k * 12 + (size_t)c * 4, (float)n[c]);
                mn[c] = fminf(mn[c], p[c]);
                mx[c] = fmaxf(mx[c], p[c]);
            }
            put_f32(buf + uv_off + (size_t)k * 8, (float)u);
            put_f32(buf + uv_off + (size_t)k * 8 + 4, (float)v);
        }
    /* cross(dP/du, dP/dv) points outwards, so (00, 10, 01) winds CCW seen from outside. */
    size_t q = 0;
    for (int j = 0; j < SEG_V; j++)
        for (int i = 0; i < SEG_U; i++) {
            uint16_t a = (uint16_t)(j * (SEG_U + 1) + i), b = (uint16_t)(a + 1);
            uint16_t c = (uint16_t)(a + SEG_U + 1), d = (uint16_t)(c + 1);
            uint16_t tri[6] = {a, b, c, b, d, c};
            for (int t = 0; t < 6; t++, q++) memcpy(buf + idx_off + q * 2, &tri[t], 2);
        }

    FILE *f = fopen(argv[1], "wb");
    if (!f) {
        perror(argv[1]);
        free(buf);
        return 1;
    }
    fprintf(f,
            "{\n"
            "  \"asset\": {\"version\": \"2.0\", \"generator\": \"nacre tools/gen_fixture.c\"},\n"
            "  \"scene\": 0,\n"
            "  \"scenes\": [{\"nodes\": [0]}],\n"
            "  \"nodes\": [\n"
            "    {\"name\": \"lift\", \"translation\": [0, 0.02, 0], \"children\": [1]},\n"
            "    {\"name\": \"torus\", \"mesh\": 0, \"scale\": [0.5, 0.5, 0.5],\n"
            "     \"rotation\": [-0.70710678118654752, 0, 0, 0.70710678118654752]}\n"
            "  ],\n"
            "  \"meshes\": [{\"name\": \"torus\", \"primitives\": [{\"attributes\": "
            "{\"POSITION\": 0, \"NORMAL\": 1, \"TEXCOORD_0\": 2}, \"indices\": 3, \"mode\": 4}]}],\n"
            "  \"accessors\": [\n"
            "    {\"bufferView\": 0, \"componentType\": 5126, \"count\": %d, \"type\": \"VEC3\",\n"
            "     \"min\": [%.9g, %.9g, %.9g], \"max\": [%.9g, %.9g, %.9g]},\n"
            "    {\"bufferView\": 1, \"componentType\": 5126, \"count\": %d, \"type\": \"VEC3\"},\n"
            "    {\"bufferView\": 2, \"componentType\": 5126, \"count\": %d, \"type\": \"VEC2\"},\n"
            "    {\"bufferView\": 3, \"componentType\": 5123, \"count\": %d, \"type\": \"SCALAR\"}\n"
            "  ],\n"
            "  \"bufferViews\": [\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34962},\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34962},\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34962},\n"
            "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": 34963}\n"
            "  ],\n"
            "  \"buffers\": [{\"byteLength\": %zu, \"uri\": \"data:application/octet-stream;base64,",
            NV, mn[0], mn[1], mn[2], mx[0], mx[1], mx[2], NV, NV, NI, pos_off, (size_t)NV * 12,
            nrm_off, (size_t)NV * 12, uv_off, (size_t)NV * 8, idx_off, (size_t)NI * 2, total);
    base64(f, buf, total);
    fprintf(f, "\"}]\n}\n");
    free(buf);
    if (fclose(f) != 0) {
        perror(argv[1]);
        return 1;
    }
    return 0;
}
