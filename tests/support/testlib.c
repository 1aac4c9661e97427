#include "testlib.h"

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "nacre/util.h"

int nt_passed, nt_failed;

static bool listing;
static FILE *list_out;     /* the real stdout under -l */
static const char *only;   /* -t NAME */
static const char *prefixes[16]; /* -p PREFIX (repeatable): cases whose names start with one */
static int prefix_count;
static int matched;
static char **seen;        /* every case name so far, to refuse a repeat */
static int seen_count;

int nt_init(int argc, char **argv, const char *suite)
{
    int kept = 1;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "-l")) {
            listing = true;
        } else if (!strcmp(argv[i], "-t")) {
            if (i + 1 >= argc) {
                fprintf(stderr, "%s: -t needs a case name (-l lists them)\n", suite);
                exit(2);
            }
            only = argv[++i];
        } else if (!strcmp(argv[i], "-p")) {
            if (i + 1 >= argc || prefix_count == (int)(sizeof prefixes / sizeof *prefixes)) {
                fprintf(stderr, "%s: -p needs a case-name prefix (at most 16 of them)\n", suite);
                exit(2);
            }
            prefixes[prefix_count++] = argv[++i];
        } else {
            argv[kept++] = argv[i];
        }
    }
    argv[kept] = NULL;
    if (listing) {
        /* The names alone on stdout: the setup's own lines (a device, a note) go to stderr. */
        fflush(stdout);
        int fd = dup(STDOUT_FILENO);
        list_out = fd >= 0 ? fdopen(fd, "w") : NULL;
        if (!list_out || dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
            fprintf(stderr, "%s: cannot set up -l\n", suite);
            exit(2);
        }
    }
    return kept;
}

int nt_cases_run(void) { return matched; }

bool nt_case(const char *name)
{
    for (int i = 0; i < seen_count; ++i)
        if (!strcmp(seen[i], name)) {
            nt_failed++;
            fprintf(stderr, "case name \"%s\" used twice: -t could not pick one\n", name);
            return false;
        }
    char **grown = realloc(seen, sizeof *seen * (size_t)(seen_count + 1));
    char *copy = malloc(strlen(name) + 1);
    if (grown) seen = grown;
    if (grown && copy) seen[seen_count++] = strcpy(copy, name);
    else free(copy);
    if (listing) {
        fprintf(list_out, "%s\n", name);
        return false;
    }
    if (only && strcmp(only, name)) return false;
    if (prefix_count) {
        bool any = false;
        for (int i = 0; i < prefix_count && !any; ++i) any = !strncmp(name, prefixes[i], strlen(prefixes[i]));
        if (!any) return false;
    }
    matched++;
    return true;
}

int nt_finish(const char *suite)
{
    for (int i = 0; i < seen_count; ++i) free(seen[i]);
    free(seen);
    seen = NULL, seen_count = 0;
    if (listing) {
        fflush(list_out);
        return nt_failed ? 1 : 0;
    }
    if (only && !matched) {
        fprintf(stderr, "%s: no case named \"%s\" (-l lists them)\n", suite, only);
        return 2;
    }
    if (prefix_count && !matched) {
        /* A split of a suite that runs nothing is a broken split, not a pass. */
        fprintf(stderr, "%s: no case starts with \"%s\"%s (-l lists them)\n", suite, prefixes[0],
                prefix_count > 1 ? " or the other prefixes" : "");
        return 2;
    }
    printf("%s: %d passed, %d failed\n", suite, nt_passed, nt_failed);
    return nt_failed ? 1 : 0;
}

double nt_now_s(void) { return nacre_now_ms() * 1e-3; }

const char *nt_src(const char *rel)
{
    static char buf[4096];
    const char *root = getenv("NACRE_SOURCE_DIR");
    snprintf(buf, sizeof buf, "%s/%s", root ? root : ".", rel);
    return buf;
}

const char *nt_write_temp(const char *name, const char *text)
{
    static char buf[4096];
    if (strlen(name) > 512) return NULL;
    const char *bin = getenv("NACRE_BINARY_DIR");
    char dir[3072];
    snprintf(dir, sizeof dir, "%s/test-scratch", bin ? bin : "/tmp");
    mkdir(dir, 0755);
    snprintf(buf, sizeof buf, "%s/%s", dir, name);
    FILE *f = fopen(buf, "wb");
    if (!f) return NULL;
    fputs(text, f);
    fclose(f);
    return buf;
}
