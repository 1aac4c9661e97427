/* Which specialization constants a SPIR-V module declares and which it uses, and the offsets
 * of a block's members: small walks of the binary (tests only; no SPIRV-Tools at run time). */
#ifndef NACRE_TEST_SPIRV_USES_H
#define NACRE_TEST_SPIRV_USES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Bit i of *declared: some OpDecorate gives SpecId i (ids 0..63). Bit i of *used: that spec
 * constant is reachable from a function body, an execution mode or the workgroup size, directly
 * or through the constants, types and variables built from it. A word whose operand kind is not
 * known counts as an id, so an unknown opcode can only add uses. False (with a message on
 * stderr) when the module is malformed. */
bool spirv_spec_uses(const uint32_t *code, size_t words, uint64_t *declared, uint64_t *used);

/* The Offset decoration of member `member` of the struct named `type` (OpName, OpMemberName),
 * or -1 when the module names no such struct or member. */
long spirv_member_offset(const uint32_t *code, size_t words, const char *type, const char *member);
/* The ArrayStride of a runtime array of the struct named `type`, or -1. */
long spirv_array_stride(const uint32_t *code, size_t words, const char *type);

#endif
