/* Specialization-constant uses in SPIR-V (spirv_uses.h): ids reached from function bodies,
 * followed through the global definitions they name. Opcode numbers and operand layouts are
 * those of the SPIR-V 1.x specification, section 3. */
#include "spirv_uses.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum {
    OP_STRING = 7, OP_EXT_INST_IMPORT = 11, OP_TYPE_VOID = 19, OP_TYPE_FORWARD_POINTER = 39,
    OP_CONSTANT_TRUE = 41, OP_SPEC_CONSTANT_OP = 52, OP_FUNCTION = 54, OP_FUNCTION_END = 56,
    OP_UNDEF = 1, OP_VARIABLE = 59, OP_DECORATE = 71, OP_EXECUTION_MODE_ID = 331, OP_DECORATE_ID = 332,
    DEC_SPEC_ID = 1, DEC_BUILTIN = 11, BUILTIN_WORKGROUP_SIZE = 25,
};

/* Whether operand word `pos` (1 = the word after the opcode) of an instruction is a literal
 * rather than an id. `ins` is the instruction, for OpSpecConstantOp's inner opcode. */
static bool literal(uint32_t op, uint32_t pos, const uint32_t *ins)
{
    switch (op) {
    case 7: case 11: return pos >= 2;            /* OpString, OpExtInstImport: the string */
    case 8: return pos >= 2;                     /* OpLine: line, column */
    case 12: return pos == 4;                    /* OpExtInst: instruction number */
    case 21: case 22: return pos >= 2;           /* OpTypeInt, OpTypeFloat: width, signedness */
    case 23: case 24: return pos == 3;           /* OpTypeVector, OpTypeMatrix: count */
    case 25: return pos >= 3;                    /* OpTypeImage: dim, depth, arrayed, ms, sampled, format */
    case 31: return pos >= 2;                    /* OpTypeOpaque: name */
    case 32: return pos == 2;                    /* OpTypePointer: storage class */
    case 43: case 45: case 50: return pos >= 3;  /* OpConstant, OpConstantSampler, OpSpecConstant */
    case 52:                                     /* OpSpecConstantOp: opcode, then its operands */
        return pos == 3 || (pos > 3 && literal(ins[3], pos - 1, ins));
    case 54: return pos == 3;                    /* OpFunction: function control */
    case 59: return pos == 3;                    /* OpVariable: storage class */
    case 61: return pos >= 4;                    /* OpLoad: memory operands */
    case 62: case 63: return pos >= 3;           /* OpStore, OpCopyMemory: memory operands */
    case 79: return pos >= 5;                    /* OpVectorShuffle: components */
    case 81: return pos >= 4;                    /* OpCompositeExtract: indices */
    case 82: return pos >= 5;                    /* OpCompositeInsert: indices */
    /* Image instructions: the image-operands mask (the operands after it are ids). */
    case 87: case 88: case 91: case 92: case 95: case 98:
    case 305: case 306: case 309: case 310: case 313: case 320: return pos == 5;
    case 89: case 90: case 93: case 94: case 96: case 97:
    case 307: case 308: case 311: case 312: case 314: case 315: return pos == 6;
    case 99: return pos == 4;                    /* OpImageWrite */
    case 246: return pos >= 3;                   /* OpLoopMerge: loop control */
    case 247: return pos == 2;                   /* OpSelectionMerge: selection control */
    case 250: return pos >= 4;                   /* OpBranchConditional: weights */
    case 251: return pos >= 3 && (pos - 3) % 2 == 0; /* OpSwitch: 32-bit case values */
    case 331: return pos == 2;                   /* OpExecutionModeId: the mode */
    case 332: return pos == 2;                   /* OpDecorateId: the decoration */
    default: return false;
    }
}

/* The operand position of the id a global instruction defines; 0 for debug, annotation and
 * mode-setting instructions, which define nothing a use can reach. */
static uint32_t defined_at(uint32_t op)
{
    if (op == OP_STRING || op == OP_EXT_INST_IMPORT) return 1;
    if (op >= OP_TYPE_VOID && op < OP_TYPE_FORWARD_POINTER) return 1;
    if (op == OP_UNDEF || op == OP_VARIABLE || (op >= OP_CONSTANT_TRUE && op <= OP_SPEC_CONSTANT_OP)) return 2;
    return 0;
}

typedef struct walk {
    uint32_t bound;
    size_t *def;    /* word offset of each id's global definition, 0 if none */
    bool *live;
    uint32_t *stack;
    uint32_t depth;
} walk;

static void reach(walk *w, uint32_t id)
{
    if (id == 0 || id >= w->bound || w->live[id]) return;
    w->live[id] = true;
    w->stack[w->depth++] = id;
}

/* Marks the id operands of the instruction at `at` (all but `skip`, the id it defines). */
static void reach_operands(walk *w, const uint32_t *code, size_t at, uint32_t skip)
{
    uint32_t op = code[at] & 0xffffu, wc = code[at] >> 16;
    for (uint32_t pos = 1; pos < wc; ++pos)
        if (pos != skip && !literal(op, pos, code + at)) reach(w, code[at + pos]);
}

bool spirv_spec_uses(const uint32_t *code, size_t words, uint64_t *declared, uint64_t *used)
{
    *declared = *used = 0;
    if (words < 5 || code[0] != 0x07230203u) {
        fprintf(stderr, "spirv: not a SPIR-V module\n");
        return false;
    }
    walk w = {.bound = code[3]};
    w.def = calloc(w.bound, sizeof *w.def);
    w.live = calloc(w.bound, sizeof *w.live);
    w.stack = calloc(w.bound, sizeof *w.stack);
    int *spec_id = malloc(w.bound * sizeof *spec_id);
    bool ok = w.def && w.live && w.stack && spec_id;
    for (uint32_t i = 0; ok && i < w.bound; ++i) spec_id[i] = -1;
    bool in_function = false;
    for (size_t at = 5; ok && at < words;) {
        uint32_t op = code[at] & 0xffffu, wc = code[at] >> 16;
        if (wc == 0 || at + wc > words) {
            fprintf(stderr, "spirv: bad word count %u at word %zu\n", wc, at);
            ok = false;
            break;
        }
        if (op == OP_FUNCTION) in_function = true;
        if (in_function) {
            reach_operands(&w, code, at, 0);
        } else if (op == OP_DECORATE && wc >= 4 && code[at + 1] < w.bound) {
            if (code[at + 2] == DEC_SPEC_ID) {
                if (code[at + 3] >= 64) {
                    fprintf(stderr, "spirv: SpecId %u out of range\n", code[at + 3]);
                    ok = false;
                }
                spec_id[code[at + 1]] = (int)code[at + 3];
            }
            if (code[at + 2] == DEC_BUILTIN && code[at + 3] == BUILTIN_WORKGROUP_SIZE) reach(&w, code[at + 1]);
        } else if (op == OP_EXECUTION_MODE_ID || op == OP_DECORATE_ID) {
            reach_operands(&w, code, at, 0);
        } else {
            uint32_t d = defined_at(op);
            if (d && d < wc && code[at + d] < w.bound) w.def[code[at + d]] = at;
        }
        if (op == OP_FUNCTION_END) in_function = false;
        at += wc;
    }
    while (ok && w.depth > 0) {
        uint32_t id = w.stack[--w.depth];
        if (w.def[id]) reach_operands(&w, code, w.def[id], defined_at(code[w.def[id]] & 0xffffu));
    }
    for (uint32_t i = 0; ok && i < w.bound; ++i)
        if (spec_id[i] >= 0) {
            *declared |= 1ull << spec_id[i];
            if (w.live[i]) *used |= 1ull << spec_id[i];
        }
    if (!(w.def && w.live && w.stack && spec_id)) fprintf(stderr, "spirv: out of memory\n");
    free(w.def);
    free(w.live);
    free(w.stack);
    free(spec_id);
    return ok;
}

/* The id of the struct named `type` (OpName), or 0. */
static uint32_t struct_named(const uint32_t *code, size_t words, const char *type)
{
    for (size_t at = 5; at < words;) {
        uint32_t op = code[at] & 0xffffu, wc = code[at] >> 16;
        if (!wc || at + wc > words) return 0;
        if (op == 5 && wc >= 3 && !strncmp((const char *)&code[at + 2], type, 4 * (wc - 2))) return code[at + 1];
        at += wc;
    }
    return 0;
}

long spirv_member_offset(const uint32_t *code, size_t words, const char *type, const char *member)
{
    uint32_t id = struct_named(code, words, type);
    long index = -1;
    for (size_t at = 5; id && at < words; at += code[at] >> 16) {
        uint32_t op = code[at] & 0xffffu, wc = code[at] >> 16;
        if (!wc || at + wc > words) return -1;
        if (op == 6 && wc >= 4 && code[at + 1] == id && !strncmp((const char *)&code[at + 3], member, 4 * (wc - 3)))
            index = (long)code[at + 2]; /* OpMemberName */
        if (op == 72 && wc >= 5 && code[at + 1] == id && (long)code[at + 2] == index && code[at + 3] == 35)
            return (long)code[at + 4]; /* OpMemberDecorate Offset, after its OpMemberName (debug before annotations) */
    }
    return -1;
}

long spirv_array_stride(const uint32_t *code, size_t words, const char *type)
{
    uint32_t id = struct_named(code, words, type), array = 0;
    for (size_t at = 5; id && at < words; at += code[at] >> 16) {
        uint32_t op = code[at] & 0xffffu, wc = code[at] >> 16;
        if (!wc || at + wc > words) return -1;
        if (op == 29 && wc == 3 && code[at + 2] == id) array = code[at + 1]; /* OpTypeRuntimeArray */
    }
    for (size_t at = 5; array && at < words; at += code[at] >> 16) {
        uint32_t op = code[at] & 0xffffu, wc = code[at] >> 16;
        if (op == 71 && wc == 4 && code[at + 1] == array && code[at + 2] == 6) return (long)code[at + 3];
    }
    return -1;
}
