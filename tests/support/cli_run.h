/* Running the nacre CLI from a test (test_phys, test_fit): a scratch directory of the test's own,
 * the command's output kept there, and the files the test writes and reads in it. */
#ifndef NACRE_CLI_RUN_H
#define NACRE_CLI_RUN_H

#include <stdbool.h>

#include "nacre/nacre.h"

/* The binary ($NACRE_BINARY_DIR/nacre) and $NACRE_BINARY_DIR/test-scratch/NAME-PID, created. */
void cr_init(const char *name);
/* Removes the scratch directory when rc is 0 (kept to look at otherwise); returns rc. */
int cr_finish(const char *name, int rc);
/* True when `program` is an executable on $PATH. */
bool cr_on_path(const char *program);
/* Runs `nacre ARGS` (with `env` before it, may be "") with stdout and stderr in the files "out"
 * and "err" of the scratch directory; returns the exit status. */
int cr_run(const char *env, const char *args);
/* A file of the scratch directory, read whole (a static buffer, at most 64 KiB). */
char *cr_slurp(const char *name);
/* The path of `name` in the scratch directory (four at a time: a command line names several). */
const char *cr_in_dir(const char *name);
void cr_write_file(const char *name, const char *text);
/* Reads an image of the scratch directory; a failure is a failed CHECK. */
bool cr_read_image(const char *name, nacre_image *img);

#endif
