/* nacre check MATERIAL: parse, validate, summarize. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: nacre check MATERIAL\n"
               "\n"
               "Validates a material file (syntax, keys, types, ranges, textures) and prints a\n"
               "summary: layers, depths, textures, lighting mode. Errors are printed as\n"
               "file:line:col: message, with exit status 1.\n");
}

int cli_check(int argc, char **argv)
{
    const char *path = NULL;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return CLI_OK;
        }
        if (argv[i][0] == '-' && argv[i][1]) return cli_fail(CLI_USAGE, "check: unknown option \"%s\"", argv[i]);
        if (path) return cli_fail(CLI_USAGE, "check: one material at a time (got \"%s\" and \"%s\")", path, argv[i]);
        path = argv[i];
    }
    if (!path) {
        usage(stderr);
        return CLI_USAGE;
    }
    nacre_error err = {0};
    nacre_material *m = NULL;
    if (nacre_material_load(path, &m, &err) != NACRE_OK) {
        cli_material_error(&err);
        return CLI_FAIL;
    }
    int n = nacre_material_summary(m, NULL, 0);
    char *buf = malloc((size_t)n + 1);
    if (buf) {
        nacre_material_summary(m, buf, (size_t)n + 1);
        fputs(buf, stdout);
        if (n > 0 && buf[n - 1] != '\n') fputc('\n', stdout);
        free(buf);
    }
    printf("%s: ok\n", path);
    nacre_material_destroy(m);
    return CLI_OK;
}
