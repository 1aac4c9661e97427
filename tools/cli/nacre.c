/* nacre: command-line entry point. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "nacre/util.h"

static void usage(FILE *f)
{
    fprintf(f,
            "nacre %s - deep N-layer materials on Vulkan\n"
            "\n"
            "usage: nacre <command> [options]\n"
            "\n"
            "commands:\n"
            "  render MATERIAL   render a material to an image (nacre render --help)\n"
            "  check MATERIAL    validate a material file and print a summary\n"
#ifdef NACRE_HAVE_REF
            "  ref MATERIAL      converged CPU reference render (nacre ref --help)\n"
            "  bench             error against run time over the quality settings (nacre bench --help)\n"
#endif
#ifdef NACRE_HAVE_VIEW
            "  view MATERIAL     interactive viewer with live reload (nacre view --help)\n"
#endif
#ifdef NACRE_HAVE_PHYS
            "  phys MATERIAL     physical reference path traced by Blender Cycles (nacre phys --help)\n"
            "  fit MATERIAL      fit a material's free parameters to its physical reference (nacre fit --help)\n"
            "  unwrap IN -o OUT  write a glTF with a light-map TEXCOORD_1 made by Blender (nacre unwrap --help)\n"
#endif
            "\n"
            "options every command takes (docs/stability.md):\n"
            "  --max-input-bytes N    cap on a texture or glTF file's size (default 512M;\n"
            "                         also NACRE_MAX_INPUT_BYTES); N in bytes or with K, M, G\n"
            "  --max-decoded-bytes N  cap on an image's decoded pixels as float RGBA (default 1G,\n"
            "                         an 8192x8192 image; also NACRE_MAX_DECODED_BYTES)\n"
            "\n"
            "  --help            this text\n"
            "  --version         print the version\n"
            "\n"
            "docs: docs/technique.md (the model), docs/materials.md (the file format),\n"
            "      docs/physics.md (the physical scene a material stands for)\n",
            NACRE_VERSION);
}

/* Takes the input caps out of argv (every command has them), so no command parses them. */
static int take_limits(int *argc, char **argv)
{
    nacre_input_limits l = {0, 0};
    int out = 1;
    for (int i = 1; i < *argc; ++i) {
        unsigned long long *dst = !strcmp(argv[i], "--max-input-bytes")     ? &l.file_bytes
                                  : !strcmp(argv[i], "--max-decoded-bytes") ? &l.decoded_bytes
                                                                            : NULL;
        if (!dst) {
            argv[out++] = argv[i];
            continue;
        }
        if (i + 1 >= *argc || !nacre_parse_bytes(argv[i + 1], dst))
            return cli_fail(CLI_USAGE, "%s takes a size in bytes (e.g. 1073741824, 512M or 2G)", argv[i]);
        ++i;
    }
    argv[out] = NULL;
    *argc = out;
    nacre_set_input_limits(&l);
    return CLI_OK;
}

int main(int argc, char **argv)
{
    if (take_limits(&argc, argv) != CLI_OK) return CLI_USAGE;
    if (argc < 2) {
        usage(stderr);
        return CLI_USAGE;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        usage(stdout);
        return CLI_OK;
    }
    if (!strcmp(cmd, "--version")) {
        printf("nacre %s\n", NACRE_VERSION);
        return CLI_OK;
    }
    /* Outputs are replaced only when complete, so an interrupt loses only the run's own work;
     * the commands say more where they keep something (bench, phys). */
    nacre_interrupt_install("nacre");
    nacre_interrupt_set_kept("every output file as it was");
    if (!strcmp(cmd, "render")) return cli_render(argc - 1, argv + 1);
    if (!strcmp(cmd, "check")) return cli_check(argc - 1, argv + 1);
#ifdef NACRE_HAVE_REF
    if (!strcmp(cmd, "ref")) return cli_ref(argc - 1, argv + 1);
    if (!strcmp(cmd, "bench")) return cli_bench(argc - 1, argv + 1);
#endif
#ifdef NACRE_HAVE_VIEW
    if (!strcmp(cmd, "view")) return cli_view(argc - 1, argv + 1);
#endif
#ifdef NACRE_HAVE_PHYS
    if (!strcmp(cmd, "phys")) return cli_phys(argc - 1, argv + 1);
    if (!strcmp(cmd, "fit")) return cli_fit(argc - 1, argv + 1);
    if (!strcmp(cmd, "unwrap")) return cli_unwrap(argc - 1, argv + 1);
#endif
    return cli_fail(CLI_USAGE, "unknown command \"%s\" (try nacre --help)", cmd);
}
