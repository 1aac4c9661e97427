/* The physical reference's medium on the command line (tools/phys/medium.c): the forms it takes
 * (a number or R/G/B for scattering and absorption, an optional anisotropy), those it refuses,
 * and its text, which the bench's options string carries, read back to the same medium. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "phys/phys.h"
#include "testlib.h"

static void test_medium(void)
{
    phys_medium m;
    CHECK(phys_medium_parse("1,0.05", &m) && m.scatter[2] == 1 && fabsf(m.absorb[1] - 0.05f) < 1e-9f && m.g == 0);
    CHECK(phys_medium_on(&m));
    CHECK(phys_medium_parse("0.74/0.88/1.01,0.032/0.17/0.48,0.8", &m));
    CHECK(fabsf(m.scatter[0] - 0.74f) < 1e-7f && fabsf(m.scatter[2] - 1.01f) < 1e-7f && fabsf(m.absorb[2] - 0.48f) < 1e-7f &&
          fabsf(m.g - 0.8f) < 1e-7f);
    char text[160];
    phys_medium_text(&m, text, sizeof text);
    printf("text: %s\n", text);
    CHECK_STR_CONTAINS(text, "0.74/0.88/1.01,0.032/0.17/0.48,0.8");
    phys_medium back;
    CHECK(phys_medium_parse(text, &back) && !memcmp(&back, &m, sizeof m));
    CHECK(phys_medium_parse("0,0", &m) && !phys_medium_on(&m));
    static const char *const bad[] = {"", "1", "1,", ",1", "1/2,0", "1/2/3/4,0", "-1,0", "1,0,1", "1,0,-1",
                                      "1,0,0.5,2", "a,b", "1,nan", "1,0,", "1//2,0"};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; ++i) {
        memset(&m, 0x55, sizeof m);
        phys_medium keep = m;
        bool ok = phys_medium_parse(bad[i], &m);
        CHECK_MSG(!ok && !memcmp(&m, &keep, sizeof m), "\"%s\" %s", bad[i], ok ? "accepted" : "changed the output");
    }
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_phys_medium");
    NT_RUN(test_medium);
    return nt_finish("test_phys_medium");
}
