/* Minimal test helpers: CHECK macros that print the values, a pass/fail tally that ends with
 * the plain "N passed, N failed" line, and named cases that can be listed and run one at a time. */
#ifndef NACRE_TESTLIB_H
#define NACRE_TESTLIB_H

#include <stdbool.h>
#include <stdio.h>
#include <string.h>

extern int nt_passed, nt_failed;

#define CHECK(cond)                                                                   \
    do {                                                                              \
        if (cond) {                                                                   \
            nt_passed++;                                                              \
        } else {                                                                      \
            nt_failed++;                                                              \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                             \
    } while (0)

#define CHECK_MSG(cond, ...)                                                    \
    do {                                                                        \
        if (cond) {                                                             \
            nt_passed++;                                                        \
        } else {                                                                \
            nt_failed++;                                                        \
            fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                       \
            fputc('\n', stderr);                                                \
        }                                                                       \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                             \
    do {                                                                                  \
        double a_ = (a), b_ = (b), t_ = (tol);                                            \
        CHECK_MSG(fabs(a_ - b_) <= t_, "%s = %.9g, %s = %.9g, tol %.3g", #a, a_, #b, b_, t_); \
    } while (0)

#define CHECK_STR_CONTAINS(hay, needle) \
    CHECK_MSG(strstr((hay), (needle)) != NULL, "\"%s\" does not contain \"%s\"", (hay), (needle))

/* Named cases. nt_init takes the options every test binary has out of argv and returns the new
 * argc (the test's own arguments stay, in order):
 *   -l       list the cases' names, one a line on stdout, and run none (what the test prints
 *            besides goes to stderr meanwhile); nt_finish then returns 0;
 *   -t NAME  run only the case NAME; nt_finish says so and returns 2 when no case has it;
 *   -p PREFIX  (repeatable) run only the cases whose names start with one of the prefixes (how
 *            ctest splits a long suite into tests -j can spread); 2 when none matched.
 * Without them every case runs. main() runs its cases with these, in order: */
int nt_init(int argc, char **argv, const char *suite);
/* NT_RUN(test_a): test_a() as the case "test_a". */
#define NT_RUN(fn) NT_CASE(#fn, fn())
/* NT_RUN_WITH(test_b, ctx, mesh): test_b(ctx, mesh) as the case "test_b". */
#define NT_RUN_WITH(fn, ...) NT_CASE(#fn, fn(__VA_ARGS__))
/* NT_CASE(name, statement): any statement as the case `name` (unique in the binary). */
#define NT_CASE(name, ...)             \
    do {                               \
        if (nt_case(name)) {           \
            __VA_ARGS__;               \
        }                              \
    } while (0)
/* True when the case `name` is to run now; lists it under -l. A name used twice fails. */
bool nt_case(const char *name);
/* How many cases have run so far (none under -l or for an unknown -t NAME). */
int nt_cases_run(void);

/* Prints "N passed, N failed" and returns the exit code (0 when none failed); see nt_init for
 * -l and -t. */
int nt_finish(const char *suite);
/* Seconds on a monotonic clock (nacre_now_ms), for the times the tests print. */
double nt_now_s(void);
/* Path under the source tree (NACRE_SOURCE_DIR, else "."); static buffer, one at a time. */
const char *nt_src(const char *rel);
/* Writes `text` to a fresh file under the build's test scratch dir; returns its path (static). */
const char *nt_write_temp(const char *name, const char *text);

#endif
