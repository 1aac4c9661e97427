/* Minimal test helpers: CHECK macros that print the values, and a pass/fail tally that ends
 * with the plain "N passed, N failed" line. */
#ifndef NACRE_TESTLIB_H
#define NACRE_TESTLIB_H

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

/* Prints "N passed, N failed" and returns the exit code (0 when none failed). */
int nt_finish(const char *suite);
/* Path under the source tree (NACRE_SOURCE_DIR, else "."); static buffer, one at a time. */
const char *nt_src(const char *rel);
/* Writes `text` to a fresh file under the build's test scratch dir; returns its path (static). */
const char *nt_write_temp(const char *name, const char *text);

#endif
