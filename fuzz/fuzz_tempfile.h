/* Fuzz harness helper: the mesh and texture loaders take paths, so each input is written to a
 * file in a private temporary directory (made once per process) and loaded from there. */
#ifndef NACRE_FUZZ_TEMPFILE_H
#define NACRE_FUZZ_TEMPFILE_H

#include <stddef.h>
#include <stdint.h>

/* Writes data to "<private dir>/input<ext>" and returns that path (static), or NULL. */
const char *fuzz_write_temp(const uint8_t *data, size_t size, const char *ext);

#endif
