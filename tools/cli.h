/* The nacre CLI's shared helpers: argument parsing and messages. Commands use only the
 * public API (nacre/nacre.h). */
#ifndef NACRE_CLI_H
#define NACRE_CLI_H

#include <stdbool.h>

#include "nacre/nacre.h"

/* Exit codes: 0 ok, 1 failure at run time, 2 bad command line. */
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };

int cli_render(int argc, char **argv);
int cli_check(int argc, char **argv);
int cli_ref(int argc, char **argv);   /* NACRE_HAVE_REF */
int cli_bench(int argc, char **argv); /* NACRE_HAVE_REF */
int cli_view(int argc, char **argv);  /* NACRE_HAVE_VIEW */

/* Prints "nacre: <msg>" to stderr. */
void cli_error(const char *fmt, ...);
/* Parses "A,B[,C]" floats; returns how many were read (0 on a malformed string). */
int cli_parse_floats(const char *s, float *out, int max);
bool cli_parse_int(const char *s, int lo, int hi, int *out);
bool cli_parse_size(const char *s, int *w, int *h);
/* Log callback: validation errors always go to stderr; warnings when user != NULL (verbose). */
void cli_log(void *user, nacre_log_level level, const char *msg);

#endif
