/* Conservative light-map coverage without a device (engine/gpu/conservative.h): the decision
 * (offered or not, the desc, $NACRE_CONSERVATIVE, an embedded context), the rasterization
 * state's chain a light-map pipeline is built with (present, overestimating, iff enabled and
 * asked for), the words the stats and nacre check print, and the program it runs. */
#include <string.h>

#include "conservative.h"
#include "testlib.h"
#include "variant.h"

static void test_decide(void)
{
    CHECK(nacre_conservative_decide(true, false, false, NULL) == NACRE_COVERAGE_ON);
    CHECK(nacre_conservative_decide(false, false, false, NULL) == NACRE_COVERAGE_NOT_OFFERED);
    CHECK(nacre_conservative_decide(true, false, true, NULL) == NACRE_COVERAGE_OFF_DESC);
    CHECK(nacre_conservative_decide(false, false, true, NULL) == NACRE_COVERAGE_NOT_OFFERED);
    CHECK(nacre_conservative_decide(true, true, false, NULL) == NACRE_COVERAGE_EXTERNAL);
    CHECK(nacre_conservative_decide(false, true, false, "test-draws") == NACRE_COVERAGE_EXTERNAL);
    static const char *const OFF[] = {"0", "off", "OFF", "No", "false"};
    for (size_t i = 0; i < sizeof OFF / sizeof OFF[0]; ++i)
        CHECK_MSG(nacre_conservative_decide(true, false, false, OFF[i]) == NACRE_COVERAGE_OFF_ENV, "%s", OFF[i]);
    static const char *const ON[] = {"", "1", "on", "yes", "00", "offx", "of"};
    for (size_t i = 0; i < sizeof ON / sizeof ON[0]; ++i)
        CHECK_MSG(nacre_conservative_decide(true, false, false, ON[i]) == NACRE_COVERAGE_ON, "\"%s\"", ON[i]);
    CHECK(nacre_conservative_decide(false, false, false, "test-draws") == NACRE_COVERAGE_TEST_DRAWS);
    CHECK(nacre_conservative_decide(true, false, true, "test-draws") == NACRE_COVERAGE_TEST_DRAWS);
}

static void test_chain(void)
{
    const VkPipelineRasterizationDepthClipStateCreateInfoEXT next = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_DEPTH_CLIP_STATE_CREATE_INFO_EXT};
    VkPipelineRasterizationConservativeStateCreateInfoEXT info, untouched;
    memset(&untouched, 0xab, sizeof untouched);
    const nacre_conservative on = {.enabled = true, .draws = true, .overestimation = 0.5f};
    const nacre_conservative off = {.why = NACRE_COVERAGE_NOT_OFFERED};
    const nacre_conservative test = {.draws = true, .why = NACRE_COVERAGE_TEST_DRAWS};
    /* Not enabled, or not a conservative pipeline: the chain as it was, the struct unwritten. */
    const nacre_conservative *none[] = {NULL, &off, &test};
    for (int i = 0; i < 3; ++i)
        for (int ask = 0; ask < 2; ++ask) {
            info = untouched;
            CHECK(nacre_conservative_chain(none[i], ask, &info, &next) == &next);
            CHECK(nacre_conservative_chain(none[i], ask, &info, NULL) == NULL);
            CHECK(memcmp(&info, &untouched, sizeof info) == 0);
        }
    info = untouched;
    CHECK(nacre_conservative_chain(&on, false, &info, &next) == &next);
    CHECK(memcmp(&info, &untouched, sizeof info) == 0);
    /* Enabled and asked for: overestimation with no extra size, before the rest of the chain. */
    const void *head = nacre_conservative_chain(&on, true, &info, &next);
    CHECK(head == &info);
    CHECK(info.sType == VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_CONSERVATIVE_STATE_CREATE_INFO_EXT);
    CHECK(info.pNext == &next);
    CHECK(info.flags == 0);
    CHECK(info.conservativeRasterizationMode == VK_CONSERVATIVE_RASTERIZATION_MODE_OVERESTIMATE_EXT);
    CHECK(info.extraPrimitiveOverestimationSize == 0.0f);
    CHECK(nacre_conservative_chain(&on, true, &info, NULL) == &info && info.pNext == NULL);
}

static void test_words(void)
{
    const nacre_conservative on = {.enabled = true, .draws = true};
    const nacre_conservative test = {.draws = true, .why = NACRE_COVERAGE_TEST_DRAWS};
    CHECK(strcmp(nacre_conservative_name(&on), "conservative") == 0);
    CHECK(strcmp(nacre_conservative_name(&test), "skirts") == 0);
    CHECK(strcmp(nacre_conservative_name(&(nacre_conservative){0}), "skirts") == 0);
    CHECK(strcmp(nacre_conservative_name(NULL), "skirts") == 0);
    CHECK_STR_CONTAINS(nacre_conservative_reason(NACRE_COVERAGE_ON), "VK_EXT_conservative_rasterization");
    CHECK_STR_CONTAINS(nacre_conservative_reason(NACRE_COVERAGE_NOT_OFFERED), "lacks");
    CHECK_STR_CONTAINS(nacre_conservative_reason(NACRE_COVERAGE_OFF_DESC), "no_conservative_raster");
    CHECK_STR_CONTAINS(nacre_conservative_reason(NACRE_COVERAGE_OFF_ENV), "NACRE_CONSERVATIVE");
    CHECK_STR_CONTAINS(nacre_conservative_reason(NACRE_COVERAGE_EXTERNAL), "application");
    CHECK_STR_CONTAINS(nacre_conservative_reason(NACRE_COVERAGE_TEST_DRAWS), "test-draws");
    for (int w = NACRE_COVERAGE_NOT_OFFERED; w <= NACRE_COVERAGE_TEST_DRAWS; ++w)
        CHECK_STR_CONTAINS(nacre_conservative_reason((nacre_coverage_why)w), "skirts");
}

/* The conservative pass is the light map's own raster, overestimated: the same pipeline key but
 * the program, so it writes what the light-map pass writes; with its depth target, the light-map
 * keys alone carry it. */
static void test_program(void)
{
    const nacre_program_info *lm = nacre_program_get(NACRE_PROG_LIGHTMAP);
    const nacre_program_info *c = nacre_program_get(NACRE_PROG_LIGHTMAP_CONS);
    CHECK(c && lm && !c->depth && c->second != NACRE_MOD_none && c->first != lm->first && c->second != lm->second);
    uint32_t spec[NACRE_SPEC_COUNT];
    for (int i = 0; i < NACRE_SPEC_COUNT; ++i) spec[i] = 0x9e3779b9u * (uint32_t)(i + 1);
    const uint32_t formats[] = {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT};
    for (int f = 0; f < 2; ++f)
        for (int stretch = 0; stretch < 2; ++stretch) {
            nacre_variant_targets t = {
                .lm_format = formats[f], .color_format = VK_FORMAT_R16G16B16A16_SFLOAT, .stretch = stretch};
            nacre_variant_key a = nacre_variant_key_make(spec, NACRE_PROG_LIGHTMAP, &t);
            nacre_variant_key b = nacre_variant_key_make(spec, NACRE_PROG_LIGHTMAP_CONS, &t);
            CHECK(a.program == NACRE_PROG_LIGHTMAP && b.program == NACRE_PROG_LIGHTMAP_CONS);
            CHECK(a.depth_format == 0 && b.depth_format == 0);
            b.program = a.program;
            CHECK_MSG(memcmp(&a, &b, sizeof a) == 0, "format %u, stretch %d", formats[f], stretch);
            /* Where the pass is drawn both have its depth target, and nothing else changes. */
            t.lm_depth = true;
            nacre_variant_key ad = nacre_variant_key_make(spec, NACRE_PROG_LIGHTMAP, &t);
            nacre_variant_key bd = nacre_variant_key_make(spec, NACRE_PROG_LIGHTMAP_CONS, &t);
            CHECK(ad.depth_format == NACRE_LM_DEPTH_FORMAT && bd.depth_format == NACRE_LM_DEPTH_FORMAT);
            ad.depth_format = 0;
            CHECK(memcmp(&a, &ad, sizeof a) == 0);
            for (int p = 0; p < NACRE_PROG_COUNT; ++p)
                if (p != NACRE_PROG_LIGHTMAP && p != NACRE_PROG_LIGHTMAP_CONS) {
                    nacre_variant_key x = nacre_variant_key_make(spec, (nacre_program)p, &t);
                    t.lm_depth = false;
                    nacre_variant_key y = nacre_variant_key_make(spec, (nacre_program)p, &t);
                    t.lm_depth = true;
                    CHECK_MSG(memcmp(&x, &y, sizeof x) == 0, "%s", nacre_program_name((nacre_program)p));
                }
        }
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "conservative");
    NT_RUN(test_decide);
    NT_RUN(test_chain);
    NT_RUN(test_words);
    NT_RUN(test_program);
    return nt_finish("conservative");
}
