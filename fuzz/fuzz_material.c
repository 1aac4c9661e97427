/* libFuzzer target: the material parser (nacre_material_parse) and the summary of whatever it
 * accepts. Texture paths resolve against materials/ (relative to the working directory, the
 * source root under ctest), so inputs can name the sample textures and reach the texture checks. */
#include <stddef.h>
#include <stdint.h>

#include "nacre/material.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    nacre_material *m = NULL;
    nacre_error err = {0};
    if (nacre_material_parse((const char *)data, size, "fuzz.json", "materials", &m, &err) == NACRE_OK) {
        char buf[4096];
        nacre_material_summary(m, buf, sizeof buf);
        nacre_material_destroy(m);
    }
    return 0;
}
