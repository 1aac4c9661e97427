/* Pipeline keys against the shaders, CPU only: for every program of shaders/programs.def, the
 * key nacre_variant_key_make builds keeps exactly the specialization constants the program's
 * SPIR-V uses. A constant the shader reads but the key drops makes two different pipelines
 * share a cache entry; one the key keeps but the shader never reads splits the cache for
 * nothing. Deliberate differences are the EXCEPTIONS below, each with its reason. */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spirv_uses.h"
#include "spv_program.h"
#include "testlib.h"
#include "variant.h"

static const struct { const uint32_t *code; size_t words; } MODULES[NACRE_MOD_COUNT] = {
#define NACRE_MODULE(var, source, define, use) NACRE_MODULE_##use(var)
#define NACRE_MODULE_program(var) [NACRE_MOD_##var] = {nacre_spv_##var, NACRE_ARRAY_LEN(nacre_spv_##var)},
#define NACRE_MODULE_peak(var)
#define NACRE_MODULE_skin(var) /* skin.c creates its own */
#include "programs.def"
#undef NACRE_MODULE_program
#undef NACRE_MODULE_peak
#undef NACRE_MODULE_skin
};

#define SC(n) [NACRE_SC_##n] = #n
static const char *const SC_NAMES[NACRE_SPEC_COUNT] = {
    SC(LAYERS), SC(TAPS), SC(LIGHTING), SC(BASE_LO), SC(BASE_HI), SC(OPMAP_LO), SC(OPMAP_HI),
    SC(NORMAL_LO), SC(NORMAL_HI), SC(SPECULAR), SC(STRETCH), SC(SHADOWING), SC(BLUR_BASE), SC(LIGHTS), SC(LM_UV),
    SC(LIGHT_CHANNELS), SC(BASE_CHANNELS), SC(INTERREFLECTION), SC(OPTICS), SC(IOR), SC(BASE_PYRAMID),
    SC(ABSORPTION), SC(SURFACE), SC(SHADOWS), SC(SEAMS), SC(IOR_RI)};

enum { ANY = -1 };
/* Where the key keeps other bits than the SPIR-V reads: the bits it keeps, and why. */
static const struct {
    nacre_program prog;
    int sc, lighting; /* ANY, or only under this NACRE_SC_LIGHTING */
    uint32_t keep;
    const char *why;
} EXCEPTIONS[] = {
    {NACRE_PROG_LIGHTMAP, NACRE_SC_NORMAL_LO, ANY, 1u,
     "the light map lights the outer layer only: has_normal_map(0) reads bit 0"},
    {NACRE_PROG_LIGHTMAP, NACRE_SC_NORMAL_HI, ANY, 0u,
     "has_normal_map(0) names the high word (layers 32..63) but never reads it"},
    {NACRE_PROG_LIGHTMAP_CONS, NACRE_SC_NORMAL_LO, ANY, 1u, "the light map's shaders: bit 0 alone"},
    {NACRE_PROG_LIGHTMAP_CONS, NACRE_SC_NORMAL_HI, ANY, 0u, "the light map's shaders: never read"},
    {NACRE_PROG_COMPOSITE_FRAG, NACRE_SC_SHADOWING, NACRE_LIGHTING_LIGHTMAP, 0u,
     "with light maps, shadowing is in the light maps: the composite's light_t it scales is unread (but by OPTICS 2)"},
    {NACRE_PROG_COMPOSITE_COMP, NACRE_SC_SHADOWING, NACRE_LIGHTING_LIGHTMAP, 0u,
     "with light maps, shadowing is in the light maps: the composite's light_t it scales is unread (but by OPTICS 2)"},
    {NACRE_PROG_GBUFFER, NACRE_SC_SURFACE, ANY, NACRE_SURFACE_VERTEX_COLOR,
     "the G-buffer (and its vertex shader, shared with the composite) writes the vertex colour alone"},
};

static uint64_t declared_by[NACRE_PROG_COUNT], used_by[NACRE_PROG_COUNT];

static bool module_uses(nacre_module m, uint64_t *declared, uint64_t *used)
{
    uint64_t d = 0, u = 0;
    if (m == NACRE_MOD_none) return true;
    bool ok = spirv_spec_uses(MODULES[m].code, MODULES[m].words, &d, &u);
    *declared |= d;
    *used |= u;
    return ok;
}

/* The reflection itself, on a hand-assembled compute module: %a feeds only an unused
 * OpSpecConstantOp, %b appears only as literals equal to its id (storage classes, a constant's
 * value), %c reaches the function through OpSpecConstantOp. */
static void test_reflection(void)
{
    const uint32_t a = 6, b = 7, c = 8;
    const uint32_t code[] = {
        0x07230203u, 0x00010000u, 0, 13, 0,
        (2u << 16) | 17, 1,                             /* OpCapability Shader */
        (3u << 16) | 14, 0, 1,                          /* OpMemoryModel Logical GLSL450 */
        (5u << 16) | 15, 5, 1, 0x6e69616du, 0,          /* OpEntryPoint GLCompute %1 "main" */
        (6u << 16) | 16, 1, 17, 1, 1, 1,                /* OpExecutionMode %1 LocalSize 1 1 1 */
        (4u << 16) | 71, a, 1, 0,                       /* OpDecorate %a SpecId 0 */
        (4u << 16) | 71, b, 1, 1,                       /* OpDecorate %b SpecId 1 */
        (4u << 16) | 71, c, 1, 2,                       /* OpDecorate %c SpecId 2 */
        (2u << 16) | 19, 2,                             /* %2 = OpTypeVoid */
        (3u << 16) | 33, 3, 2,                          /* %3 = OpTypeFunction %2 */
        (4u << 16) | 21, 4, 32, 1,                      /* %4 = OpTypeInt 32 1 */
        (4u << 16) | 32, 5, 7, 4,                       /* %5 = OpTypePointer Function %4 */
        (4u << 16) | 50, 4, a, 3,                       /* %a = OpSpecConstant %4 3 */
        (4u << 16) | 50, 4, b, 0,                       /* %b = OpSpecConstant %4 0 */
        (4u << 16) | 50, 4, c, b,                       /* %c = OpSpecConstant %4 7 */
        (6u << 16) | 52, 4, 9, 128, c, c,               /* %9 = OpSpecConstantOp %4 IAdd %c %c */
        (6u << 16) | 52, 4, 10, 128, a, a,              /* %10 = OpSpecConstantOp %4 IAdd %a %a */
        (5u << 16) | 54, 2, 1, 0, 3,                    /* %1 = OpFunction %2 None %3 */
        (2u << 16) | 248, 11,                           /* %11 = OpLabel */
        (4u << 16) | 59, 5, 12, 7,                      /* %12 = OpVariable %5 Function */
        (3u << 16) | 62, 12, 9,                         /* OpStore %12 %9 */
        (1u << 16) | 253,                               /* OpReturn */
        (1u << 16) | 56,                                /* OpFunctionEnd */
    };
    uint64_t declared, used;
    CHECK(spirv_spec_uses(code, NACRE_ARRAY_LEN(code), &declared, &used));
    CHECK_MSG(declared == 7u, "declared %llx", (unsigned long long)declared);
    CHECK_MSG(used == 4u, "used %llx", (unsigned long long)used);
    fprintf(stderr, "two malformed modules follow; their errors are expected:\n");
    uint32_t bad[NACRE_ARRAY_LEN(code)];
    memcpy(bad, code, sizeof code);
    bad[0] = 0;
    CHECK(!spirv_spec_uses(bad, NACRE_ARRAY_LEN(bad), &declared, &used));
    memcpy(bad, code, sizeof code);
    bad[5] = (200u << 16) | 17; /* a word count past the end */
    CHECK(!spirv_spec_uses(bad, NACRE_ARRAY_LEN(bad), &declared, &used));
}

/* What every program's SPIR-V declares and uses. */
static void test_modules(void)
{
    for (int p = 0; p < NACRE_PROG_COUNT; ++p) {
        const nacre_program_info *info = nacre_program_get((nacre_program)p);
        CHECK(info != NULL);
        if (!info) continue;
        CHECK(module_uses(info->first, &declared_by[p], &used_by[p]));
        CHECK(module_uses(info->second, &declared_by[p], &used_by[p]));
        /* The pipeline sets NACRE_SPEC_COUNT constants; any other id would keep its default. */
        CHECK_MSG(declared_by[p] >> NACRE_SPEC_COUNT == 0, "%s declares SpecIds %llx", info->name,
                  (unsigned long long)declared_by[p]);
        CHECK_MSG((used_by[p] & ~declared_by[p]) == 0, "%s", info->name);
        printf("%-20s reads", info->name);
        for (int i = 0; i < NACRE_SPEC_COUNT; ++i)
            if (used_by[p] >> i & 1) printf(" %s", SC_NAMES[i]);
        printf("\n");
    }
    /* Every program reads something; the G-buffer, which writes geometry only, reads only whether
     * the light maps have a UV set of their own (two more targets then) and whether the composite
     * takes the vertex colour (one more); a pyramid level, built from the level below alone, and
     * the shadow maps' depth pass read nothing. */
    for (int p = 0; p < NACRE_PROG_COUNT; ++p)
        CHECK_MSG(p == NACRE_PROG_GBUFFER    ? used_by[p] == (1ull << NACRE_SC_LM_UV | 1ull << NACRE_SC_SURFACE)
                  : p == NACRE_PROG_PYR_DOWN || p == NACRE_PROG_SHADOW ? used_by[p] == 0
                                             : used_by[p] != 0,
                  "%s", nacre_program_name((nacre_program)p));
}

/* A material's constants with set bits in each (LIGHTING and STRETCH from the caller), so a
 * dropped one shows. */
static void material_spec(uint32_t s[NACRE_SPEC_COUNT], uint32_t lighting, bool stretch, uint32_t lm_uv)
{
    static const uint32_t MATERIAL[NACRE_SPEC_COUNT] = {
        [NACRE_SC_LAYERS] = 3,     [NACRE_SC_TAPS] = 12,       [NACRE_SC_BASE_LO] = 0x5,   [NACRE_SC_BASE_HI] = 0x1,
        [NACRE_SC_OPMAP_LO] = 0x2, [NACRE_SC_OPMAP_HI] = 0x4,  [NACRE_SC_NORMAL_LO] = 0x3, [NACRE_SC_NORMAL_HI] = 0x2,
        [NACRE_SC_SPECULAR] = 1,   [NACRE_SC_SHADOWING] = 1,   [NACRE_SC_BLUR_BASE] = 1,   [NACRE_SC_LIGHTS] = 2,
        [NACRE_SC_LIGHT_CHANNELS] = 1, [NACRE_SC_BASE_CHANNELS] = 1, [NACRE_SC_INTERREFLECTION] = 1,
        /* Refraction alone: OPTICS 2 keeps SHADOWING in the light-map composite (test_closure_keeps_shadowing). */
        [NACRE_SC_OPTICS] = 1, [NACRE_SC_IOR] = 0x3fc00000u /* 1.5f */, [NACRE_SC_BASE_PYRAMID] = 1,
        [NACRE_SC_ABSORPTION] = 1, [NACRE_SC_SURFACE] = NACRE_SURFACE_EMISSION, [NACRE_SC_SHADOWS] = 0x3};
    memcpy(s, MATERIAL, sizeof MATERIAL);
    s[NACRE_SC_LIGHTING] = lighting;
    s[NACRE_SC_STRETCH] = stretch;
    s[NACRE_SC_LM_UV] = lm_uv;
}

/* The bits of constant `sc` the key depends on: each bit flipped alone, from `base`. */
static uint32_t kept_bits(const uint32_t base[NACRE_SPEC_COUNT], int sc, nacre_program prog,
                          const nacre_variant_targets *t)
{
    nacre_variant_key k0 = nacre_variant_key_make(base, prog, t);
    uint32_t kept = 0;
    for (int bit = 0; bit < 32; ++bit) {
        uint32_t s[NACRE_SPEC_COUNT];
        memcpy(s, base, sizeof s);
        s[sc] ^= 1u << bit;
        nacre_variant_key k = nacre_variant_key_make(s, prog, t);
        if (memcmp(&k, &k0, sizeof k) != 0) kept |= 1u << bit;
    }
    return kept;
}

static void test_keys(void)
{
    static const uint32_t LM_FORMATS[] = {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT};
    bool exception_seen[NACRE_ARRAY_LEN(EXCEPTIONS)] = {0};
    for (int p = 0; p < NACRE_PROG_COUNT; ++p)
        for (size_t f = 0; f < NACRE_ARRAY_LEN(LM_FORMATS); ++f)
            for (uint32_t lighting = 0; lighting <= NACRE_LIGHTING_BLURRED_NORMAL; ++lighting)
                for (int stretch = 0; stretch <= 1; ++stretch)
                for (uint32_t lm_uv = 0; lm_uv <= 1; ++lm_uv) {
                    nacre_program prog = (nacre_program)p;
                    nacre_variant_targets t = {LM_FORMATS[f], VK_FORMAT_R16G16B16A16_SFLOAT,
                                               VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R32G32_SFLOAT,
                                               VK_FORMAT_R16G16B16A16_SFLOAT, stretch, VK_FORMAT_D24_UNORM_S8_UINT,
                                               VK_FORMAT_R16G16_SFLOAT, false};
                    nacre_program run = nacre_variant_program(prog, t.lm_format);
                    uint32_t s[NACRE_SPEC_COUNT];
                    material_spec(s, lighting, stretch, lm_uv);
                    nacre_variant_key k = nacre_variant_key_make(s, prog, &t);
                    CHECK_MSG(k.program == run, "%s", nacre_program_name(prog));
                    const nacre_program_info *info = nacre_program_get(run);
                    bool lightmap = run == NACRE_PROG_LIGHTMAP || run == NACRE_PROG_LIGHTMAP_CONS;
                    /* Graphics keys carry their attachment formats, compute keys none. */
                    uint32_t colors = info->second == NACRE_MOD_none || run == NACRE_PROG_SHADOW ? 0
                                      : run == NACRE_PROG_GBUFFER    ? (lm_uv ? 5 : 3)
                                      : lightmap                     ? 1u + (uint32_t)stretch
                                                                     : 1;
                    CHECK_MSG(k.color_count == colors, "%s: %u colour attachments", info->name, k.color_count);
                    for (uint32_t c = 0; c < k.color_count; ++c)
                        CHECK_MSG(k.color_formats[c] == (lightmap ? t.lm_format
                                                         : run == NACRE_PROG_GBUFFER
                                                             ? (c == 3 ? t.gbuf_lm_uv_format
                                                                : c == 4 ? t.gbuf_lm_frame_format
                                                                         : t.gbuf_format)
                                                             : t.color_format),
                                  "%s: attachment %u", info->name, c);
                    /* The camera passes carry the depth format (an application's in nacre_renderer_record). */
                    /* ... but the shadow maps, nacre's own D32 images. */
                    uint32_t depth = run == NACRE_PROG_SHADOW ? (uint32_t)VK_FORMAT_D32_SFLOAT : info->depth ? t.depth_format : 0u;
                    CHECK_MSG(k.depth_format == depth, "%s: depth format %u", info->name, k.depth_format);
                    for (int sc = 0; sc < NACRE_SPEC_COUNT; ++sc) {
                        uint32_t want = used_by[run] >> sc & 1 ? ~0u : 0u;
                        const char *why = "the SPIR-V reads it";
                        if (!want) why = "the SPIR-V never reads it";
                        for (size_t e = 0; e < NACRE_ARRAY_LEN(EXCEPTIONS); ++e)
                            if (EXCEPTIONS[e].prog == run && EXCEPTIONS[e].sc == sc &&
                                (EXCEPTIONS[e].lighting == ANY || (uint32_t)EXCEPTIONS[e].lighting == lighting)) {
                                want = EXCEPTIONS[e].keep;
                                why = EXCEPTIONS[e].why;
                                exception_seen[e] = true;
                            }
                        uint32_t kept = kept_bits(s, sc, prog, &t);
                        CHECK_MSG(kept == want, "%s (lm format %u, lighting %u, stretch %d, lm_uv %u): key keeps bits %08x of %s, "
                                  "want %08x: %s", info->name, t.lm_format, lighting, stretch, lm_uv, kept, SC_NAMES[sc],
                                  want, why);
                        /* What the key keeps it keeps as the material's value, in its own slot. */
                        CHECK_MSG(k.spec[sc] == (s[sc] & want), "%s: %s", info->name, SC_NAMES[sc]);
                    }
                }
    /* An exception is for a constant the SPIR-V reads; once it does not, the entry is stale. */
    for (size_t e = 0; e < NACRE_ARRAY_LEN(EXCEPTIONS); ++e) {
        CHECK_MSG(exception_seen[e], "exception %zu never applied", e);
        CHECK_MSG(used_by[EXCEPTIONS[e].prog] >> EXCEPTIONS[e].sc & 1, "%s: %s is no longer read; drop the exception",
                  nacre_program_name(EXCEPTIONS[e].prog), SC_NAMES[EXCEPTIONS[e].sc]);
    }
}

/* With Fresnel the interface's closure takes the stack's reflectance for a uniform light,
 * shadowed as the light maps are: the light-map composite keeps SHADOWING (shaders/interface.glsl). */
static void test_closure_keeps_shadowing(void)
{
    nacre_variant_targets t = {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT,
                               VK_FORMAT_R32G32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT, 0, VK_FORMAT_D24_UNORM_S8_UINT,
                               VK_FORMAT_R16G16_SFLOAT, false};
    uint32_t s[NACRE_SPEC_COUNT];
    material_spec(s, NACRE_LIGHTING_LIGHTMAP, false, 0);
    const nacre_program progs[] = {NACRE_PROG_COMPOSITE_FRAG, NACRE_PROG_COMPOSITE_COMP};
    for (size_t i = 0; i < NACRE_ARRAY_LEN(progs); ++i) {
        s[NACRE_SC_OPTICS] = 1;
        CHECK(nacre_variant_key_make(s, progs[i], &t).spec[NACRE_SC_SHADOWING] == 0);
        s[NACRE_SC_OPTICS] = 2;
        CHECK(nacre_variant_key_make(s, progs[i], &t).spec[NACRE_SC_SHADOWING] == 1);
    }
}

/* The vertex colour is one more G-buffer target, after the light-map pair when there is one, in
 * its own format; without it the key is the one it was. */
static void test_gbuffer_color(void)
{
    nacre_variant_targets t = {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                               VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R32G32_SFLOAT,
                               VK_FORMAT_R16G16B16A16_SFLOAT, false, 0, VK_FORMAT_R16G16_SFLOAT, false};
    for (uint32_t lm_uv = 0; lm_uv <= 1; ++lm_uv) {
        uint32_t s[NACRE_SPEC_COUNT] = {[NACRE_SC_LM_UV] = lm_uv, [NACRE_SC_SURFACE] = NACRE_SURFACE_EMISSION};
        nacre_variant_key plain = nacre_variant_key_make(s, NACRE_PROG_GBUFFER, &t);
        s[NACRE_SC_SURFACE] |= NACRE_SURFACE_VERTEX_COLOR;
        nacre_variant_key vc = nacre_variant_key_make(s, NACRE_PROG_GBUFFER, &t);
        CHECK(plain.color_count == (lm_uv ? 5u : 3u) && plain.spec[NACRE_SC_SURFACE] == 0);
        CHECK(vc.color_count == plain.color_count + 1 && vc.color_formats[plain.color_count] == t.gbuf_color_format);
        CHECK(vc.spec[NACRE_SC_SURFACE] == NACRE_SURFACE_VERTEX_COLOR);
    }
}

/* rgba32f light maps run the programs programs.def names for them; nothing else moves. */
static void test_f32_swap(void)
{
    CHECK(nacre_variant_program(NACRE_PROG_DILATE, VK_FORMAT_R32G32B32A32_SFLOAT) == NACRE_PROG_DILATE_F32);
    CHECK(nacre_variant_program(NACRE_PROG_PROPAGATE, VK_FORMAT_R32G32B32A32_SFLOAT) == NACRE_PROG_PROPAGATE_F32);
    CHECK(nacre_variant_program(NACRE_PROG_GAUSS_V, VK_FORMAT_R32G32B32A32_SFLOAT) == NACRE_PROG_GAUSS_V_F32);
    CHECK(nacre_variant_program(NACRE_PROG_PYR_READ, VK_FORMAT_R32G32B32A32_SFLOAT) == NACRE_PROG_PYR_READ_F32);
    for (int p = 0; p < NACRE_PROG_COUNT; ++p) {
        nacre_program prog = (nacre_program)p;
        CHECK(nacre_variant_program(prog, VK_FORMAT_R16G16B16A16_SFLOAT) == prog);
        nacre_program f = nacre_variant_program(prog, VK_FORMAT_R32G32B32A32_SFLOAT);
        CHECK(nacre_variant_program(f, VK_FORMAT_R32G32B32A32_SFLOAT) == f);
        if (f != prog)
            CHECK(p == NACRE_PROG_DILATE || p == NACRE_PROG_PROPAGATE || p == NACRE_PROG_GAUSS_V || p == NACRE_PROG_PYR_READ);
    }
    CHECK(nacre_program_get(NACRE_PROG_COUNT) == NULL);
    CHECK(strcmp(nacre_program_name(NACRE_PROG_COUNT), "?") == 0);
}

/* The names stats strings and tests match on. */
static void test_names(void)
{
    static const char *const NAMES[NACRE_PROG_COUNT] = {
        [NACRE_PROG_LIGHTMAP] = "lightmap", [NACRE_PROG_DILATE] = "dilate", [NACRE_PROG_PROPAGATE] = "propagate",
        [NACRE_PROG_COMPOSITE_FRAG] = "composite-fragment", [NACRE_PROG_GBUFFER] = "gbuffer",
        [NACRE_PROG_COMPOSITE_COMP] = "composite-compute", [NACRE_PROG_DILATE_F32] = "dilate-f32",
        [NACRE_PROG_PROPAGATE_F32] = "propagate-f32", [NACRE_PROG_GAUSS_U] = "propagate-gauss-u",
        [NACRE_PROG_GAUSS_V] = "propagate-gauss-v", [NACRE_PROG_GAUSS_V_F32] = "propagate-gauss-v-f32",
        [NACRE_PROG_PYR_SHADOW] = "propagate-pyr-shadow", [NACRE_PROG_PYR_DOWN] = "propagate-pyr-down",
        [NACRE_PROG_PYR_READ] = "propagate-pyr-read", [NACRE_PROG_PYR_READ_F32] = "propagate-pyr-read-f32",
        [NACRE_PROG_SHADOW] = "shadow", [NACRE_PROG_LIGHTMAP_CONS] = "lightmap-conservative"};
    for (int p = 0; p < NACRE_PROG_COUNT; ++p)
        CHECK_MSG(NAMES[p] && strcmp(nacre_program_name((nacre_program)p), NAMES[p]) == 0, "%d: %s", p,
                  nacre_program_name((nacre_program)p));
}

/* GpuLayer as C lays it out (shaders/shared.h: the derived members, then the key rows of
 * nacre/material_keys.def) against the offsets glslang gave every module that reads it, and its
 * size against the std430 array stride: a row the generated padding left misaligned fails here
 * as well as in the static asserts. */
#define MEMBER(f) {#f, offsetof(struct GpuLayer, f)},
#define ROW_GPU_F1(f) MEMBER(f)
#define ROW_GPU_F3(f) MEMBER(f) MEMBER(f##_pad)
#define ROW_GPU(shape, f) ROW_GPU_##shape(f)
#define ROW_NO_GPU(shape, f)
static const struct { const char *name; size_t offset; } GPU_LAYER[] = {
    MEMBER(light_radius) MEMBER(exponent) MEMBER(base_map) MEMBER(opacity_map) MEMBER(opacity_from_base)
    MEMBER(normal_map)
#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    ROW_##gpu(shape, field)
#include "nacre/material_keys.def"
#undef NACRE_KEY
};

static void test_gpu_layer_layout(void)
{
    int readers = 0;
    size_t total = 0;
    for (size_t i = 0; i < NACRE_ARRAY_LEN(GPU_LAYER); ++i) total += strstr(GPU_LAYER[i].name, "_pad") ? 4 : 0;
    for (int m = 0; m < NACRE_MOD_COUNT; ++m) {
        if (!MODULES[m].code) continue;
        long stride = spirv_array_stride(MODULES[m].code, MODULES[m].words, "GpuLayer");
        if (stride < 0) continue; /* no layer block in this module */
        readers++;
        CHECK_MSG(stride == (long)sizeof(struct GpuLayer), "module %d: GpuLayer stride %ld, C size %zu", m, stride,
                  sizeof(struct GpuLayer));
        for (size_t i = 0; i < NACRE_ARRAY_LEN(GPU_LAYER); ++i) {
            long off = spirv_member_offset(MODULES[m].code, MODULES[m].words, "GpuLayer", GPU_LAYER[i].name);
            CHECK_MSG(off == (long)GPU_LAYER[i].offset, "module %d: GpuLayer.%s at %ld in SPIR-V, %zu in C", m,
                      GPU_LAYER[i].name, off, GPU_LAYER[i].offset);
        }
    }
    CHECK_MSG(readers >= 3, "only %d modules read GpuLayer", readers);
    printf("GpuLayer: %zu bytes, %zu members (%zu bytes of padding), checked in %d modules\n", sizeof(struct GpuLayer),
           NACRE_ARRAY_LEN(GPU_LAYER), total, readers);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "variant");
    NT_RUN(test_reflection);
    NT_RUN(test_modules);
    NT_RUN(test_keys);
    NT_RUN(test_closure_keeps_shadowing);
    NT_RUN(test_gbuffer_color);
    NT_RUN(test_f32_swap);
    NT_RUN(test_names);
    NT_RUN(test_gpu_layer_layout);
    return nt_finish("variant");
}
