/* Pipeline variants: the program table and the pipeline key, pure functions of their inputs. */
#include <string.h>

#include "variant.h"

static const nacre_program_info PROGRAMS[NACRE_PROG_COUNT] = {
#define NACRE_PROGRAM(id, name, first, second, depth, f32) \
    [NACRE_PROG_##id] = {name, NACRE_MOD_##first, NACRE_MOD_##second, depth, NACRE_PROG_##f32},
#include "programs.def"
};

const nacre_program_info *nacre_program_get(nacre_program p)
{
    return (unsigned)p < NACRE_PROG_COUNT ? &PROGRAMS[p] : NULL;
}

const char *nacre_program_name(nacre_program p)
{
    const nacre_program_info *i = nacre_program_get(p);
    return i ? i->name : "?";
}

nacre_program nacre_variant_program(nacre_program prog, uint32_t lm_format)
{
    const nacre_program_info *i = nacre_program_get(prog);
    return i && lm_format == VK_FORMAT_R32G32B32A32_SFLOAT ? i->f32 : prog;
}

/* What the shadowing reads: the layer above's maps, the switch, and where UV0 is (LM_UV). */
static void keep_shadowing(nacre_variant_key *k, const uint32_t s[NACRE_SPEC_COUNT])
{
    static const int IDS[] = {NACRE_SC_BASE_LO, NACRE_SC_BASE_HI, NACRE_SC_OPMAP_LO, NACRE_SC_OPMAP_HI,
                              NACRE_SC_SHADOWING, NACRE_SC_LM_UV};
    for (size_t i = 0; i < sizeof IDS / sizeof IDS[0]; ++i) k->spec[IDS[i]] = s[IDS[i]];
}

nacre_variant_key nacre_variant_key_make(const uint32_t s[NACRE_SPEC_COUNT], nacre_program prog,
                                         const nacre_variant_targets *t)
{
    nacre_variant_key k;
    memset(&k, 0, sizeof k);
    prog = nacre_variant_program(prog, t->lm_format);
    k.program = prog;
    switch (prog) {
    case NACRE_PROG_LIGHTMAP:
    case NACRE_PROG_LIGHTMAP_CONS: /* the same shaders, but where its texels come from */
        k.spec[NACRE_SC_NORMAL_LO] = s[NACRE_SC_NORMAL_LO] & 1u; /* the outer layer's normal map only */
        k.spec[NACRE_SC_LIGHTS] = s[NACRE_SC_LIGHTS];
        k.spec[NACRE_SC_STRETCH] = s[NACRE_SC_STRETCH];
        k.spec[NACRE_SC_LM_UV] = s[NACRE_SC_LM_UV];
        k.spec[NACRE_SC_SHADOWS] = s[NACRE_SC_SHADOWS];
        k.color_count = t->stretch ? 2 : 1;
        k.color_formats[0] = k.color_formats[1] = t->lm_format;
        if (t->lm_depth) k.depth_format = NACRE_LM_DEPTH_FORMAT;
        break;
    case NACRE_PROG_DILATE:
    case NACRE_PROG_DILATE_F32:
        k.spec[NACRE_SC_STRETCH] = s[NACRE_SC_STRETCH];
        k.spec[NACRE_SC_LM_UV] = s[NACRE_SC_LM_UV];
        k.spec[NACRE_SC_SEAMS] = s[NACRE_SC_SEAMS];
        break;
    case NACRE_PROG_PROPAGATE:
    case NACRE_PROG_PROPAGATE_F32:
    case NACRE_PROG_GAUSS_U:
        keep_shadowing(&k, s);
        k.spec[NACRE_SC_TAPS] = s[NACRE_SC_TAPS];
        k.spec[NACRE_SC_STRETCH] = s[NACRE_SC_STRETCH];
        k.spec[NACRE_SC_LIGHT_CHANNELS] = s[NACRE_SC_LIGHT_CHANNELS];
        k.spec[NACRE_SC_SEAMS] = s[NACRE_SC_SEAMS];
        break;
    case NACRE_PROG_PYR_SHADOW: /* the shadowing alone: no radius, one level for every channel */
        keep_shadowing(&k, s);
        break;
    case NACRE_PROG_PYR_DOWN: /* one level from the one below: no constant at all */
        break;
    case NACRE_PROG_PYR_READ: /* the pyramid and the density alone */
    case NACRE_PROG_PYR_READ_F32:
        k.spec[NACRE_SC_STRETCH] = s[NACRE_SC_STRETCH];
        k.spec[NACRE_SC_LIGHT_CHANNELS] = s[NACRE_SC_LIGHT_CHANNELS];
        k.spec[NACRE_SC_SEAMS] = s[NACRE_SC_SEAMS];
        break;
    case NACRE_PROG_GAUSS_V: /* reads the temporary alone: no layer maps, no shadowing */
    case NACRE_PROG_GAUSS_V_F32:
        k.spec[NACRE_SC_TAPS] = s[NACRE_SC_TAPS];
        k.spec[NACRE_SC_STRETCH] = s[NACRE_SC_STRETCH];
        k.spec[NACRE_SC_LIGHT_CHANNELS] = s[NACRE_SC_LIGHT_CHANNELS];
        k.spec[NACRE_SC_SEAMS] = s[NACRE_SC_SEAMS];
        break;
    case NACRE_PROG_SHADOW: /* positions alone into depth: one pipeline for every object */
        k.depth_format = VK_FORMAT_D32_SFLOAT;
        break;
    case NACRE_PROG_GBUFFER:
        k.depth_format = t->depth_format ? t->depth_format : VK_FORMAT_D32_SFLOAT;
        k.color_count = 3;
        k.color_formats[0] = k.color_formats[1] = k.color_formats[2] = t->gbuf_format;
        k.spec[NACRE_SC_LM_UV] = s[NACRE_SC_LM_UV];
        if (s[NACRE_SC_LM_UV]) { /* the light-map UV and its 2x2 as two more targets */
            k.color_count = 5;
            k.color_formats[3] = t->gbuf_lm_uv_format, k.color_formats[4] = t->gbuf_lm_frame_format;
        }
        k.spec[NACRE_SC_SURFACE] = s[NACRE_SC_SURFACE] & NACRE_SURFACE_VERTEX_COLOR;
        if (k.spec[NACRE_SC_SURFACE]) /* the vertex colour after them */
            k.color_formats[k.color_count++] = t->gbuf_color_format;
        break;
    case NACRE_PROG_COMPOSITE_FRAG:
        k.depth_format = t->depth_format ? t->depth_format : VK_FORMAT_D32_SFLOAT;
        k.color_count = 1;
        k.color_formats[0] = t->color_format;
        /* fall through */
    default:
        memcpy(k.spec, s, sizeof k.spec);
        k.spec[NACRE_SC_STRETCH] = 0; /* the composite reads density per pixel */
        /* In the light maps; but the interface's closure takes the stack's reflectance for a
         * uniform light, shadowed as the light maps are (shaders/interface.glsl). */
        if (s[NACRE_SC_LIGHTING] == NACRE_LIGHTING_LIGHTMAP && s[NACRE_SC_OPTICS] != 2u) k.spec[NACRE_SC_SHADOWING] = 0;
        break;
    }
    return k;
}
