/* The checked atomic writer of nacre/util.h through the API (issue 24): every writer on a full
 * disk (the NACRE_FAULT_WRITE seam) keeps the old file and says why; the memory stream; the
 * input caps' parsing and precedence. tests/test_cli_lost.sh has the CLI's side. */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io.h"
#include "nacre/material.h"
#include "nacre/util.h"
#include "testlib.h"

static char dir[4200];

static const char *in_dir(const char *name)
{
    static char p[4400];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return p;
}

static void precious(const char *path)
{
    FILE *f = fopen(path, "wb");
    fputs("precious", f);
    fclose(f);
}

static bool is_precious(const char *path)
{
    char buf[16] = "";
    FILE *f = fopen(path, "rb");
    if (!f) return false;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return !strcmp(buf, "precious");
}

static int temporaries(void)
{
    int n = 0;
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d));) n += strstr(e->d_name, ".tmp") != NULL;
    if (d) closedir(d);
    return n;
}

static void test_full_disk(void)
{
    char err[1024];
    static const char data[10000] = {1};
    precious(in_dir("a.bin"));
    setenv("NACRE_FAULT_WRITE", "ENOSPC@4096", 1);
    CHECK(!nacre_write_file_atomic(in_dir("a.bin"), NULL, data, sizeof data, err, sizeof err));
    CHECK_STR_CONTAINS(err, "a.bin: write failed: No space left on device (4096 of 10000 bytes written");
    CHECK(is_precious(in_dir("a.bin")));

    /* A stream: the formatting succeeds, the commit fails, the old file stays. */
    nacre_atomic_file a;
    precious(in_dir("b.txt"));
    CHECK(nacre_atomic_open(&a, in_dir("b.txt"), err, sizeof err));
    for (int i = 0; i < 2000; i++) fprintf(a.f, "line %d\n", i);
    CHECK(!nacre_atomic_commit(&a, err, sizeof err));
    CHECK_STR_CONTAINS(err, "b.txt: write failed: No space left on device");
    CHECK(is_precious(in_dir("b.txt")));

    /* Every image format, and the material writer. */
    float px[16 * 16 * 4];
    for (size_t i = 0; i < sizeof px / sizeof px[0]; i++) px[i] = (float)(i % 7) / 7.0f;
    setenv("NACRE_FAULT_WRITE", "ENOSPC", 1);
    const char *names[] = {"c.png", "c.jpg", "c.exr"};
    for (int i = 0; i < 3; i++) {
        precious(in_dir(names[i]));
        CHECK(nacre_io_image_write_rgbaf(in_dir(names[i]), 16, 16, px, err, sizeof err) != 0);
        CHECK_STR_CONTAINS(err, "No space left on device");
        CHECK(is_precious(in_dir(names[i])));
    }
    nacre_material *m = nacre_material_create_default(2);
    nacre_error e = {0};
    precious(in_dir("m.json"));
    CHECK(nacre_material_write(m, in_dir("m.json"), &e) == NACRE_ERROR_IO);
    CHECK_STR_CONTAINS(e.message, "m.json: write failed: No space left on device");
    CHECK(is_precious(in_dir("m.json")));
    setenv("NACRE_FAULT_WRITE", "EIO:other", 1); /* only paths holding "other" */
    CHECK(nacre_material_write(m, in_dir("m.json"), &e) == NACRE_OK && !is_precious(in_dir("m.json")));
    unsetenv("NACRE_FAULT_WRITE");
    for (int i = 0; i < 3; i++) CHECK(nacre_io_image_write_rgbaf(in_dir(names[i]), 16, 16, px, err, sizeof err) == 0);
    CHECK(nacre_io_image_write_rgbaf(in_dir("c.tif"), 16, 16, px, err, sizeof err) == 0);
    int w = 0, h = 0;
    CHECK(nacre_io_image_info(in_dir("c.tif"), &w, &h, NULL, err, sizeof err) == 0 && w == 16 && h == 16);
    nacre_material_destroy(m);
    CHECK(temporaries() == 0);
}

static void test_limits(void)
{
    unsigned long long v = 0;
    CHECK(nacre_parse_bytes("1048576", &v) && v == 1048576);
    CHECK(nacre_parse_bytes("512K", &v) && v == 512ull << 10);
    CHECK(nacre_parse_bytes("64m", &v) && v == 64ull << 20);
    CHECK(nacre_parse_bytes("2G", &v) && v == 2ull << 30);
    CHECK(!nacre_parse_bytes("0", &v) && !nacre_parse_bytes("", &v) && !nacre_parse_bytes("-1", &v));
    CHECK(!nacre_parse_bytes("12T", &v) && !nacre_parse_bytes("1 G", &v) && !nacre_parse_bytes(NULL, &v));
    CHECK(!nacre_parse_bytes("99999999999999999999", &v) && !nacre_parse_bytes("17179869184G", &v));
    unsetenv("NACRE_MAX_INPUT_BYTES");
    unsetenv("NACRE_MAX_DECODED_BYTES");
    nacre_set_input_limits(NULL);
    nacre_input_limits l = nacre_input_limits_get();
    CHECK(l.file_bytes == NACRE_DEFAULT_MAX_INPUT_BYTES && l.decoded_bytes == NACRE_DEFAULT_MAX_DECODED_BYTES);
    setenv("NACRE_MAX_DECODED_BYTES", "3M", 1);
    setenv("NACRE_MAX_INPUT_BYTES", "nonsense", 1); /* ignored: the default */
    l = nacre_input_limits_get();
    CHECK(l.decoded_bytes == 3ull << 20 && l.file_bytes == NACRE_DEFAULT_MAX_INPUT_BYTES);
    nacre_set_input_limits(&(nacre_input_limits){.decoded_bytes = 5});
    CHECK(nacre_input_limits_get().decoded_bytes == 5); /* set wins over the environment */
    nacre_set_input_limits(NULL);
    unsetenv("NACRE_MAX_DECODED_BYTES");
    unsetenv("NACRE_MAX_INPUT_BYTES");
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_atomic_write");
    const char *bin = getenv("NACRE_BINARY_DIR");
    snprintf(dir, sizeof dir, "%s/test-scratch/atomic-XXXXXX", bin ? bin : "/tmp");
    char parent[4200];
    snprintf(parent, sizeof parent, "%s/test-scratch", bin ? bin : "/tmp");
    mkdir(parent, 0755);
    if (!mkdtemp(dir)) {
        snprintf(dir, sizeof dir, "/tmp/nacre-atomic-XXXXXX");
        if (!mkdtemp(dir)) return 1;
    }
    NT_RUN(test_full_disk);
    NT_RUN(test_limits);
    return nt_finish("test_atomic_write");
}
