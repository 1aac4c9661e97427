/* Images: sRGB encode/decode against known values, PNG/EXR/TIFF round trips, the atomic write,
 * compare() on known inputs, and broken or hostile files that must give clean errors. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <unistd.h>

#include "io.h"
#include "nacre/image.h"
#include "testlib.h"

/* ---- files ---- */

static const char *scratch_dir(void)
{
    static char dir[2048];
    const char *bin = getenv("NACRE_BINARY_DIR");
    /* a directory of its own, so the leftover-temp check sees only this test's files */
    snprintf(dir, sizeof dir, "%.2000s/test-scratch", bin ? bin : "/tmp");
    mkdir(dir, 0755);
    snprintf(dir, sizeof dir, "%.2000s/test-scratch/image", bin ? bin : "/tmp");
    mkdir(dir, 0755);
    return dir;
}

/* A path in the scratch dir; several live at once, so each call has its own slot. */
static const char *scratch(const char *name)
{
    static char bufs[8][4096];
    static int next;
    char *b = bufs[next++ % 8];
    snprintf(b, 4096, "%.2000s/%.1000s", scratch_dir(), name);
    return b;
}

static int write_bytes(const char *path, const void *d, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    size_t w = n ? fwrite(d, 1, n, f) : 0;
    return fclose(f) == 0 && w == n ? 0 : -1;
}

/* Whole file into a malloc'd buffer; NULL when unreadable. */
static uint8_t *read_bytes(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *d = malloc(len > 0 ? (size_t)len : 1);
    *n = len > 0 ? fread(d, 1, (size_t)len, f) : 0;
    fclose(f);
    return d;
}

static int leftover_temps(void)
{
    int n = 0;
    DIR *d = opendir(scratch_dir());
    if (!d) return -1;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp")) n++;
    closedir(d);
    return n;
}

/* Sends fd 2 to a file while the library runs, so a test can see that it printed nothing (the
 * engine never prints). The file comes back as a string; free it. */
static int saved_stderr = -1;
static void capture_stderr(void)
{
    fflush(stderr);
    saved_stderr = dup(2);
    int fd = open(scratch("stderr.txt"), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 2), close(fd);
}
static char *release_stderr(void)
{
    fflush(stderr);
    if (saved_stderr >= 0) dup2(saved_stderr, 2), close(saved_stderr);
    saved_stderr = -1;
    size_t n = 0;
    uint8_t *d = read_bytes(scratch("stderr.txt"), &n);
    char *s = malloc(n + 1);
    if (d) memcpy(s, d, n);
    s[n] = 0;
    free(d);
    return s;
}

/* ---- a minimal PNG writer (stored deflate), so tests control every byte ---- */

static uint32_t crc32_png(const uint8_t *d, size_t n, uint32_t c)
{
    c = ~c;
    for (size_t i = 0; i < n; i++) {
        c ^= d[i];
        for (int k = 0; k < 8; k++) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
    }
    return ~c;
}

static void be32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24), p[1] = (uint8_t)(v >> 16), p[2] = (uint8_t)(v >> 8), p[3] = (uint8_t)v;
}

static size_t chunk(uint8_t *out, const char *type, const uint8_t *data, uint32_t len)
{
    be32(out, len);
    memcpy(out + 4, type, 4);
    if (len) memcpy(out + 8, data, len);
    be32(out + 8 + len, crc32_png(out + 4, 4 + (size_t)len, 0));
    return 12 + (size_t)len;
}

/* Writes a PNG of raw samples (big-endian for 16-bit). colour type: 0 grey, 4 grey+alpha,
 * 2 rgb, 6 rgba. The IHDR size may lie (hdr_w/hdr_h) to build hostile headers. */
static const char *write_png(const char *name, uint32_t hdr_w, uint32_t hdr_h, int w, int h,
                             int depth, int ctype, const uint8_t *samples)
{
    int ch = ctype == 0 ? 1 : ctype == 4 ? 2 : ctype == 2 ? 3 : 4;
    size_t row = (size_t)w * (size_t)ch * (size_t)(depth / 8);
    size_t raw_n = (row + 1) * (size_t)h;
    uint8_t *raw = malloc(raw_n + 1);
    for (int y = 0; y < h; y++) {
        raw[(size_t)y * (row + 1)] = 0; /* filter: none */
        memcpy(raw + (size_t)y * (row + 1) + 1, samples + (size_t)y * row, row);
    }
    size_t zcap = raw_n + raw_n / 65535 * 5 + 16;
    uint8_t *z = malloc(zcap);
    size_t zn = 0;
    z[zn++] = 0x78, z[zn++] = 0x01;
    size_t pos = 0;
    do {
        size_t blk = raw_n - pos > 65535 ? 65535 : raw_n - pos;
        z[zn++] = pos + blk == raw_n ? 1 : 0;
        z[zn++] = (uint8_t)blk, z[zn++] = (uint8_t)(blk >> 8);
        z[zn++] = (uint8_t)~blk, z[zn++] = (uint8_t)(~blk >> 8);
        memcpy(z + zn, raw + pos, blk);
        zn += blk, pos += blk;
    } while (pos < raw_n);
    uint32_t a = 1, b = 0;
    for (size_t i = 0; i < raw_n; i++) a = (a + raw[i]) % 65521, b = (b + a) % 65521;
    be32(z + zn, b << 16 | a), zn += 4;

    uint8_t *png = malloc(zn + 128);
    size_t n = 0;
    memcpy(png, "\x89PNG\r\n\x1a\n", 8), n = 8;
    uint8_t ihdr[13];
    be32(ihdr, hdr_w), be32(ihdr + 4, hdr_h);
    ihdr[8] = (uint8_t)depth, ihdr[9] = (uint8_t)ctype, ihdr[10] = ihdr[11] = ihdr[12] = 0;
    n += chunk(png + n, "IHDR", ihdr, 13);
    n += chunk(png + n, "IDAT", z, (uint32_t)zn);
    n += chunk(png + n, "IEND", NULL, 0);
    const char *path = scratch(name);
    int rc = write_bytes(path, png, n);
    free(raw), free(z), free(png);
    return rc == 0 ? path : NULL;
}

/* ---- sRGB ---- */

static void test_srgb_encode(void)
{
    /* linear values and their 8-bit sRGB codes (IEC 61966-2-1, rounded) */
    const float lin[] = {0.0f, 1.0f, 0.5f, 0.0031308f, 0.2f, 0.001f, NAN, -1.0f, 2.0f, INFINITY};
    const int code[] = {0, 255, 188, 10, 124, 3, 0, 0, 255, 255};
    const float alpha[] = {0.5f, 1.0f, 0.0f, 0.25f, NAN, 2.0f, 1, 1, 1, 1};
    const int acode[] = {128, 255, 0, 64, 0, 255, 255, 255, 255, 255};
    enum { N = 10 };
    float px[N * 4];
    for (int i = 0; i < N; i++) px[i * 4] = px[i * 4 + 1] = px[i * 4 + 2] = lin[i], px[i * 4 + 3] = alpha[i];
    const char *path = scratch("srgb_codes.png");
    nacre_error err = {0};
    nacre_result r = nacre_image_write(path, &(nacre_image){N, 1, px}, &err);
    CHECK_MSG(r == NACRE_OK, "%s", err.message);
    uint8_t *raw = NULL;
    int w = 0, h = 0;
    char msg[1024] = "";
    CHECK_MSG(nacre_io_image_load_rgba8(path, 0, 0, &raw, &w, &h, msg, sizeof msg) == 0, "%s", msg);
    if (!raw) return;
    CHECK(w == N && h == 1);
    for (int i = 0; i < N; i++) {
        CHECK_MSG(raw[i * 4] == code[i] && raw[i * 4 + 1] == code[i] && raw[i * 4 + 2] == code[i],
                  "linear %g -> %d %d %d, want %d", lin[i], raw[i * 4], raw[i * 4 + 1], raw[i * 4 + 2], code[i]);
        CHECK_MSG(raw[i * 4 + 3] == acode[i], "alpha %g -> %d, want %d (alpha is not encoded)", alpha[i],
                  raw[i * 4 + 3], acode[i]);
    }
    free(raw);
}

static void test_srgb_decode(void)
{
    /* 8-bit sRGB codes and their linear values */
    const uint8_t codes[] = {0, 255, 188, 10, 124, 3};
    const double lin[] = {0.0, 1.0, 0.5028864580, 0.0030352698, 0.2015562538, 0.0009105810};
    enum { N = 6 };
    uint8_t s[N * 4];
    for (int i = 0; i < N; i++) s[i * 4] = s[i * 4 + 1] = s[i * 4 + 2] = codes[i], s[i * 4 + 3] = 128;
    const char *path = write_png("srgb_decode.png", N, 1, N, 1, 8, 6, s);
    nacre_image img = {0};
    nacre_error err = {0};
    CHECK_MSG(nacre_image_read(path, &img, &err) == NACRE_OK, "%s", err.message);
    if (img.rgba) {
        for (int i = 0; i < N; i++) {
            CHECK_NEAR(img.rgba[i * 4], lin[i], 2e-7);
            CHECK_NEAR(img.rgba[i * 4 + 2], lin[i], 2e-7);
            CHECK_NEAR(img.rgba[i * 4 + 3], 128.0 / 255.0, 1e-7); /* alpha stays linear */
        }
    }
    nacre_image_free(&img);
    CHECK(img.rgba == NULL && img.width == 0);

    /* 16-bit: 32768/65535 is sRGB 0.5000076 -> linear 0.2140482 */
    uint8_t s16[2] = {0x80, 0x00};
    path = write_png("srgb16.png", 1, 1, 1, 1, 16, 0, s16);
    CHECK_MSG(nacre_image_read(path, &img, &err) == NACRE_OK, "%s", err.message);
    if (img.rgba) {
        CHECK_NEAR(img.rgba[0], 0.2140482, 2e-6);
        CHECK_NEAR(img.rgba[1], 0.2140482, 2e-6);
        CHECK_NEAR(img.rgba[3], 1.0, 0);
    }
    nacre_image_free(&img);
}

/* ---- round trips ---- */

static float *pattern(int w, int h, double lo, double hi)
{
    float *px = malloc((size_t)w * (size_t)h * 4 * sizeof *px);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            for (int c = 0; c < 4; c++) {
                double t = fmod(0.37 * x + 0.61 * y + 0.23 * c + 0.05 * x * y, 1.0);
                px[((size_t)y * (size_t)w + (size_t)x) * 4 + (size_t)c] = (float)(lo + (hi - lo) * t);
            }
    return px;
}

static void round_trip(const char *name, double lo, double hi, double tol_abs, double tol_rel,
                       int check_alpha)
{
    enum { W = 13, H = 7 };
    float *px = pattern(W, H, lo, hi);
    nacre_image in = {W, H, px}, out = {0};
    nacre_error err = {0};
    const char *path = scratch(name);
    CHECK_MSG(nacre_image_write(path, &in, &err) == NACRE_OK, "%s: %s", name, err.message);
    CHECK_MSG(nacre_image_read(path, &out, &err) == NACRE_OK, "%s: %s", name, err.message);
    if (out.rgba) {
        CHECK(out.width == W && out.height == H);
        double worst = 0;
        int bad = 0;
        for (int i = 0; i < W * H * 4; i++) {
            if (i % 4 == 3 && !check_alpha) continue;
            double d = fabs((double)out.rgba[i] - px[i]);
            if (d > tol_abs + tol_rel * fabs(px[i])) bad++;
            if (d > worst) worst = d;
        }
        CHECK_MSG(bad == 0, "%s: %d values off, worst %g", name, bad, worst);
    }
    nacre_image_free(&out);
    free(px);
}

static void test_round_trips(void)
{
    /* 8-bit sRGB: a code step is at most 0.5/255 * 2.3 (the EOTF's slope at 1) in linear */
    round_trip("rt.png", 0.0, 1.0, 0.0046, 0.0, 1);
    round_trip("rt.tif", 0.0, 1.0, 0.0046, 0.0, 1);
    /* half floats: 11 significant bits; negative and > 1 values survive */
    round_trip("rt.exr", -2.0, 50.0, 1e-4, 1.0 / 1024, 1);

    /* JPEG is lossy and has no alpha: a flat colour survives, alpha reads as 1 */
    enum { W = 16, H = 16 };
    float px[W * H * 4];
    for (int i = 0; i < W * H; i++) px[i * 4] = 0.5f, px[i * 4 + 1] = 0.2f, px[i * 4 + 2] = 0.05f, px[i * 4 + 3] = 0.3f;
    nacre_image out = {0};
    nacre_error err = {0};
    const char *path = scratch("rt.jpg");
    CHECK_MSG(nacre_image_write(path, &(nacre_image){W, H, px}, &err) == NACRE_OK, "%s", err.message);
    CHECK_MSG(nacre_image_read(path, &out, &err) == NACRE_OK, "%s", err.message);
    if (out.rgba) {
        CHECK_NEAR(out.rgba[0], 0.5, 0.01);
        CHECK_NEAR(out.rgba[1], 0.2, 0.01);
        CHECK_NEAR(out.rgba[2], 0.05, 0.01);
        CHECK_NEAR(out.rgba[3], 1.0, 0);
    }
    nacre_image_free(&out);
}

/* ---- atomic writes ---- */

static void test_atomic(void)
{
    float px[4 * 4 * 4];
    for (int i = 0; i < 64; i++) px[i] = (float)(i % 5) / 4.0f;
    nacre_image img = {4, 4, px};
    nacre_error err = {0};

    /* a directory that does not exist */
    char bad[4096];
    snprintf(bad, sizeof bad, "%s/no/such/dir/out.png", scratch_dir());
    CHECK(nacre_image_write(bad, &img, &err) == NACRE_ERROR_IO);
    CHECK_STR_CONTAINS(err.message, "out.png");
    CHECK_STR_CONTAINS(err.message, "No such file");

    /* existing files stay byte-identical when a write fails */
    const char *keep_png = scratch("keep.png");
    CHECK(nacre_image_write(keep_png, &img, &err) == NACRE_OK);
    size_t n0 = 0, n1 = 0;
    uint8_t *before = read_bytes(keep_png, &n0);
    CHECK(before && n0 > 8);
    CHECK(nacre_image_write(keep_png, &(nacre_image){0, 4, px}, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK(nacre_image_write(keep_png, &(nacre_image){4, 4, NULL}, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK(nacre_image_write(keep_png, &(nacre_image){20000, 1, px}, &err) == NACRE_ERROR_IO);
    CHECK_STR_CONTAINS(err.message, "at most 16384");
    uint8_t *after = read_bytes(keep_png, &n1);
    CHECK(after && n1 == n0 && memcmp(before, after, n0) == 0);
    free(after);

    const char *keep_xyz = scratch("keep.xyz");
    CHECK(write_bytes(keep_xyz, before, n0) == 0);
    CHECK(nacre_image_write(keep_xyz, &img, &err) == NACRE_ERROR_IO);
    CHECK_STR_CONTAINS(err.message, "unsupported output format");
    after = read_bytes(keep_xyz, &n1);
    CHECK(after && n1 == n0 && memcmp(before, after, n0) == 0);
    free(after);

    /* the target is a directory: the image is written to the temp file, the rename fails, and
     * the temp file must go */
    const char *dir_png = scratch("is_a_dir.png");
    mkdir(dir_png, 0755);
    CHECK(nacre_image_write(dir_png, &img, &err) == NACRE_ERROR_IO);
    CHECK_STR_CONTAINS(err.message, "is_a_dir.png");
    struct stat st;
    CHECK(stat(dir_png, &st) == 0 && S_ISDIR(st.st_mode));
    CHECK_MSG(leftover_temps() == 0, "%d temporary files left in %s", leftover_temps(), scratch_dir());

    /* a successful write replaces the old file */
    for (int i = 0; i < 64; i++) px[i] = 1.0f - px[i];
    CHECK(nacre_image_write(keep_png, &img, &err) == NACRE_OK);
    after = read_bytes(keep_png, &n1);
    CHECK(after && (n1 != n0 || memcmp(before, after, n0) != 0));
    free(after);
    free(before);
    nacre_image back = {0};
    CHECK(nacre_image_read(keep_png, &back, &err) == NACRE_OK);
    if (back.rgba) CHECK_NEAR(back.rgba[0], 1.0, 1e-6);
    nacre_image_free(&back);
    CHECK(leftover_temps() == 0);
}

/* ---- compare ---- */

static void test_compare(void)
{
    float a[2 * 2 * 4], b[2 * 2 * 4];
    for (int i = 0; i < 16; i++) a[i] = b[i] = 0.5f;
    b[4] = 0.6f; /* pixel 1, red: one of 12 RGB values differs by 0.1 */
    b[7] = 0.0f; /* alpha is not compared */
    nacre_image ia = {2, 2, a}, ib = {2, 2, b};
    nacre_image_diff d;
    nacre_error err = {0};
    CHECK(nacre_image_compare(&ia, &ib, &d, &err) == NACRE_OK);
    double rmse = sqrt(0.1 * 0.1 / 12);
    CHECK_NEAR(d.rmse, rmse, 1e-7);
    CHECK_NEAR(d.max_abs, 0.1, 1e-7);
    CHECK_NEAR(d.psnr_db, 20 * log10(1 / rmse), 1e-4);
    CHECK_NEAR(d.psnr_db, 30.7918, 1e-3);
    CHECK_NEAR(d.mean_a[0], 0.5, 1e-7);
    CHECK_NEAR(d.mean_b[0], 0.525, 1e-7);
    CHECK_NEAR(d.mean_b[1], 0.5, 1e-7);
    CHECK(d.nonfinite_a == 0 && d.nonfinite_b == 0);

    CHECK(nacre_image_compare(&ia, &ia, &d, &err) == NACRE_OK);
    CHECK(d.rmse == 0 && d.max_abs == 0 && isinf(d.psnr_db) && d.psnr_db > 0);

    /* non-finite values are counted and never look close */
    b[4] = NAN;
    b[9] = INFINITY;
    b[3] = NAN; /* alpha: ignored */
    CHECK(nacre_image_compare(&ia, &ib, &d, &err) == NACRE_OK);
    CHECK(d.nonfinite_a == 0 && d.nonfinite_b == 2);
    CHECK(isinf(d.rmse) && isinf(d.max_abs) && isinf(d.psnr_db) && d.psnr_db < 0);
    CHECK_NEAR(d.mean_b[0], 0.5, 1e-7); /* over the finite values */

    nacre_image small = {1, 2, a};
    CHECK(nacre_image_compare(&ia, &small, &d, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "2x2");
}

/* ---- reading: channel expansion, values as stored, resize ---- */

static void test_load_variants(void)
{
    char msg[1024] = "";
    uint8_t *px = NULL;
    float *fx = NULL;
    int w = 0, h = 0, ch = 0;

    uint8_t grey[3] = {10, 128, 250};
    const char *path = write_png("grey.png", 3, 1, 3, 1, 8, 0, grey);
    CHECK_MSG(nacre_io_image_info(path, &w, &h, &ch, msg, sizeof msg) == 0, "%s", msg);
    CHECK(w == 3 && h == 1 && ch == 1);
    CHECK_MSG(nacre_io_image_load_rgba8(path, 0, 0, &px, &w, &h, msg, sizeof msg) == 0, "%s", msg);
    if (px) {
        CHECK(px[0] == 10 && px[1] == 10 && px[2] == 10 && px[3] == 255);
        CHECK(px[8] == 250 && px[10] == 250 && px[11] == 255);
        free(px), px = NULL;
    }
    CHECK_MSG(nacre_io_image_load_rgbaf(path, &fx, &w, &h, &ch, msg, sizeof msg) == 0, "%s", msg);
    if (fx) {
        CHECK(ch == 1);
        CHECK_NEAR(fx[4], 128.0 / 255, 1e-7); /* as stored: no colour conversion */
        CHECK_NEAR(fx[7], 1.0, 0);
        free(fx), fx = NULL;
    }

    uint8_t ga[4] = {60, 30, 200, 0};
    path = write_png("grey_alpha.png", 2, 1, 2, 1, 8, 4, ga);
    CHECK_MSG(nacre_io_image_load_rgba8(path, 0, 0, &px, &w, &h, msg, sizeof msg) == 0, "%s", msg);
    if (px) {
        CHECK(px[0] == 60 && px[1] == 60 && px[2] == 60 && px[3] == 30);
        /* colour under alpha 0 stays as stored (no premultiplication) */
        CHECK_MSG(px[4] == 200 && px[7] == 0, "got %d %d", px[4], px[7]);
        free(px), px = NULL;
    }

    uint8_t rgb[6] = {1, 2, 3, 4, 5, 6};
    path = write_png("rgb.png", 2, 1, 2, 1, 8, 2, rgb);
    CHECK_MSG(nacre_io_image_load_rgba8(path, 0, 0, &px, &w, &h, msg, sizeof msg) == 0, "%s", msg);
    if (px) {
        CHECK(px[0] == 1 && px[2] == 3 && px[3] == 255 && px[4] == 4 && px[7] == 255);
        free(px), px = NULL;
    }

    uint8_t rgba[8] = {200, 100, 50, 0, 7, 8, 9, 10};
    path = write_png("rgba.png", 2, 1, 2, 1, 8, 6, rgba);
    CHECK_MSG(nacre_io_image_load_rgba8(path, 0, 0, &px, &w, &h, msg, sizeof msg) == 0, "%s", msg);
    if (px) {
        CHECK_MSG(memcmp(px, rgba, 8) == 0, "got %d %d %d %d", px[0], px[1], px[2], px[3]);
        free(px), px = NULL;
    }

    /* resize: a flat image stays flat; a horizontal ramp keeps its mean and direction */
    enum { W = 32, H = 16 };
    static uint8_t big[W * H * 4];
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            uint8_t *p = big + (y * W + x) * 4;
            p[0] = 90, p[1] = (uint8_t)(x * 8), p[2] = 200, p[3] = 255;
        }
    path = write_png("ramp.png", W, H, W, H, 8, 6, big);
    CHECK_MSG(nacre_io_image_load_rgba8(path, 8, 4, &px, &w, &h, msg, sizeof msg) == 0, "%s", msg);
    if (px) {
        CHECK(w == 8 && h == 4);
        int flat = 0;
        double mean_g = 0;
        for (int i = 0; i < 32; i++) {
            if (abs(px[i * 4] - 90) > 1 || abs(px[i * 4 + 2] - 200) > 1 || px[i * 4 + 3] < 254) flat++;
            mean_g += px[i * 4 + 1] / 32.0;
        }
        CHECK_MSG(flat == 0, "%d resized pixels changed a flat channel", flat);
        CHECK_NEAR(mean_g, 124.0, 3.0); /* mean of 0, 8, ..., 248 */
        CHECK(px[1] < px[4 * 4 + 1] && px[4 * 4 + 1] < px[7 * 4 + 1]);
        free(px), px = NULL;
    }
}

/* ---- broken and hostile files ---- */

static void expect_bad(const char *path, const char *label, const char *needle)
{
    char msg[1024] = "";
    int w = -1, h = -1, ch = -1;
    uint8_t *px = (uint8_t *)1;
    float *fx = (float *)1;
    if (needle) {
        CHECK_MSG(nacre_io_image_info(path, &w, &h, &ch, msg, sizeof msg) != 0, "%s: info succeeded", label);
        CHECK_STR_CONTAINS(msg, needle);
        CHECK_STR_CONTAINS(msg, label);
    }
    msg[0] = 0;
    CHECK_MSG(nacre_io_image_load_rgba8(path, 0, 0, &px, &w, &h, msg, sizeof msg) != 0, "%s: load succeeded", label);
    CHECK(px == NULL);
    CHECK_MSG(msg[0] != 0 && strstr(msg, label), "%s: message '%s'", label, msg);
    msg[0] = 0;
    CHECK(nacre_io_image_load_rgbaf(path, &fx, &w, &h, &ch, msg, sizeof msg) != 0);
    CHECK(fx == NULL);
    nacre_image img = {0};
    nacre_error err = {0};
    CHECK(nacre_image_read(path, &img, &err) == NACRE_ERROR_IO);
    CHECK(img.rgba == NULL);
    CHECK_STR_CONTAINS(err.message, label);
}

static void test_bad_files(void)
{
    /* 70000 x 70000 RGBA in the header (with valid CRCs); the pixels are never allocated */
    uint8_t tiny[4] = {0};
    const char *path = write_png("huge_header.png", 70000, 70000, 1, 1, 8, 6, tiny);
    expect_bad(path, "huge_header.png", "70000x70000");
    path = write_png("wide_header.png", 16385, 1, 1, 1, 8, 6, tiny);
    expect_bad(path, "wide_header.png", "at most 16384");

    path = scratch("zero.png");
    write_bytes(path, "", 0);
    expect_bad(path, "zero.png", "zero.png");

    path = scratch("corrupt.png");
    write_bytes(path, "\x89PNG\r\n\x1a\n this is not a PNG stream at all", 40);
    expect_bad(path, "corrupt.png", "corrupt.png");

    path = scratch("not_an_image.png");
    write_bytes(path, "hello", 5);
    expect_bad(path, "not_an_image.png", "not_an_image.png");

    expect_bad(scratch("does_not_exist.png"), "does_not_exist.png", "does_not_exist.png");

    /* truncated: the header reads, the pixels do not */
    enum { W = 64, H = 64 };
    float *px = pattern(W, H, 0.0, 1.0);
    const char *full = scratch("full.png");
    nacre_error err = {0};
    CHECK(nacre_image_write(full, &(nacre_image){W, H, px}, &err) == NACRE_OK);
    free(px);
    size_t n = 0;
    uint8_t *bytes = read_bytes(full, &n);
    CHECK(bytes && n > 1000);
    if (bytes) {
        path = scratch("truncated.png");
        write_bytes(path, bytes, n / 2);
        expect_bad(path, "truncated.png", NULL);
        /* one flipped bit inside the pixel data */
        bytes[n / 2] ^= 0x10;
        path = scratch("bitflip.png");
        write_bytes(path, bytes, n);
        expect_bad(path, "bitflip.png", NULL);
        char msg[1024] = "";
        float *fx = NULL;
        int w, h, ch;
        CHECK(nacre_io_image_load_rgbaf(path, &fx, &w, &h, &ch, msg, sizeof msg) != 0);
        CHECK_STR_CONTAINS(msg, "CRC");
        free(bytes);
    }
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_image");
    NT_RUN(test_srgb_encode);
    NT_RUN(test_srgb_decode);
    NT_RUN(test_round_trips);
    NT_RUN(test_atomic);
    NT_RUN(test_compare);
    NT_RUN(test_load_variants);
    capture_stderr();
    NT_RUN(test_bad_files);
    char *printed = release_stderr();
    CHECK_MSG(printed[0] == 0, "something printed to stderr while reading bad files:\n%s", printed);
    free(printed);
    nacre_image_free(NULL);
    return nt_finish("test_image");
}
