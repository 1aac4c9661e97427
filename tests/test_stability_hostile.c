/* Hostile input through the CLI (the nacre binary given as argv[1]) and the API: broken, huge,
 * hostile and unsupported material files, textures and glTF meshes. Every case must give a
 * non-zero exit below 128 (no signal), a message naming the file and the problem, no sanitizer
 * report, and must leave an existing output file untouched (and no temporary file beside it).
 * The files are generated here, in the build's scratch directory; `--dump DIR` writes the small
 * ones to DIR instead, which is how fuzz/corpus/ got its hostile seeds.
 *
 * CPU only (links nacre_core): under the sanitizers this test keeps leak checking, and so does
 * every CLI run that fails before creating a Vulkan device; the runs that reach the renderer get
 * detect_leaks=0, because lavapipe itself leaks. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io.h"
#include "nacre/image.h"
#include "nacre/material.h"
#include "nacre/mesh.h"
#include "testlib.h"

static const char *nacre_bin;
static char dir[1024];     /* scratch directory for this test */
static const char *dump;   /* --dump DIR: only write the inputs */

/* A ring of buffers, so a few paths can be live at once in one call's arguments. */
static const char *path_of(const char *name)
{
    static char buf[32][2048];
    static int i;
    i = (i + 1) % 32;
    snprintf(buf[i], sizeof buf[i], "%s/%s", dump ? dump : dir, name);
    return buf[i];
}

static const char *write_bytes(const char *name, const void *data, size_t n)
{
    const char *p = path_of(name);
    FILE *f = fopen(p, "wb");
    CHECK_MSG(f != NULL, "cannot write %s", p);
    if (!f) return p;
    if (n) fwrite(data, 1, n, f);
    fclose(f);
    return p;
}

static const char *write_text(const char *name, const char *text) { return write_bytes(name, text, strlen(text)); }

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *b = malloc(cap + 1);
    for (size_t got; b && (got = fread(b + n, 1, cap - n, f)) > 0;) {
        n += got;
        if (n == cap) {
            char *nb = realloc(b, cap * 2 + 1);
            if (!nb) break;
            b = nb, cap *= 2;
        }
    }
    fclose(f);
    if (b) b[n] = '\0';
    if (len) *len = n;
    return b;
}

/* ---- PNG bytes, CRCs right, so each case reaches the check it is meant for ---- */

static uint32_t crc32_of(const uint8_t *d, size_t n, uint32_t c)
{
    c = ~c;
    for (size_t i = 0; i < n; i++) {
        c ^= d[i];
        for (int k = 0; k < 8; k++) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
}

static size_t put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24), p[1] = (uint8_t)(v >> 16), p[2] = (uint8_t)(v >> 8), p[3] = (uint8_t)v;
    return 4;
}

static size_t chunk(uint8_t *out, const char *type, const uint8_t *data, uint32_t n)
{
    size_t p = put32(out, n);
    memcpy(out + p, type, 4), p += 4;
    if (n) memcpy(out + p, data, n), p += n;
    p += put32(out + p, crc32_of(out + 4, 4 + n, 0));
    return p;
}

/* A PNG whose IHDR says w x h, colour type 6, with `idat` as its image data (stored deflate
 * blocks make valid data without zlib). */
static size_t png(uint8_t *out, uint32_t w, uint32_t h, const uint8_t *idat, uint32_t idat_len)
{
    static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    uint8_t ihdr[13];
    put32(ihdr, w), put32(ihdr + 4, h);
    ihdr[8] = 8, ihdr[9] = 6, ihdr[10] = ihdr[11] = ihdr[12] = 0;
    size_t p = 0;
    memcpy(out, sig, 8), p = 8;
    p += chunk(out + p, "IHDR", ihdr, 13);
    p += chunk(out + p, "IDAT", idat, idat_len);
    p += chunk(out + p, "IEND", NULL, 0);
    return p;
}

/* zlib stream of `raw` in stored (uncompressed) blocks, with its Adler-32. */
static uint32_t zstored(uint8_t *out, const uint8_t *raw, uint32_t n)
{
    uint32_t p = 0, a = 1, b = 0;
    out[p++] = 0x78, out[p++] = 0x01;
    for (uint32_t at = 0; at < n || (n == 0 && at == 0);) {
        uint32_t len = n - at > 65535 ? 65535 : n - at;
        out[p++] = at + len == n ? 1 : 0;
        out[p++] = (uint8_t)len, out[p++] = (uint8_t)(len >> 8);
        out[p++] = (uint8_t)~len, out[p++] = (uint8_t)(~len >> 8);
        memcpy(out + p, raw + at, len), p += len, at += len;
        if (n == 0) break;
    }
    for (uint32_t i = 0; i < n; i++) a = (a + raw[i]) % 65521, b = (b + a) % 65521;
    p += (uint32_t)put32(out + p, b << 16 | a);
    return p;
}

/* ---- running the CLI ---- */

typedef struct run {
    int exited, code, signaled, sig;
    char *err, *out;
} run;

/* Runs nacre with args; leaks: whether the child keeps leak checking under ASan. */
static run run_cli(const char *const *args, bool leaks)
{
    run r = {0};
    char err_path[2100], out_path[2100];
    snprintf(err_path, sizeof err_path, "%s/cli.err", dir);
    snprintf(out_path, sizeof out_path, "%s/cli.out", dir);
    pid_t pid = fork();
    if (pid == 0) {
        int e = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644), o = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(e, 2), dup2(o, 1);
        close(e), close(o);
        /* Leak checking for the runs that never create a Vulkan device. */
        setenv("ASAN_OPTIONS", leaks ? "detect_leaks=1" : "detect_leaks=0", 1);
        alarm(120); /* a hang is a failure too: SIGALRM shows up as a signal */
        const char *argv[32] = {nacre_bin};
        int n = 1;
        for (; args[n - 1] && n < 31; n++) argv[n] = args[n - 1];
        argv[n] = NULL;
        execv(nacre_bin, (char *const *)argv);
        _exit(126);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    r.exited = WIFEXITED(st), r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.signaled = WIFSIGNALED(st), r.sig = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
    r.err = read_all(err_path, NULL);
    r.out = read_all(out_path, NULL);
    if (!r.err) r.err = calloc(1, 1);
    if (!r.out) r.out = calloc(1, 1);
    return r;
}

static const char *base(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

/* Whether the scratch dir holds a file whose name starts with ".keep.png.tmp": the atomic
 * writer's temporary. */
static bool temp_left(void)
{
    DIR *d = opendir(dir);
    bool found = false;
    for (struct dirent *e; d && (e = readdir(d));) found = found || !strncmp(e->d_name, ".keep.png.tmp", 13);
    if (d) closedir(d);
    return found;
}

static int cases_run;

/* One hostile run: fails cleanly, says what and where, leaves keep.png as it was. */
static void expect_refusal(const char *label, const char *const *args, const char *needle, const char *name,
                           bool leaks)
{
    char keep[2100];
    snprintf(keep, sizeof keep, "%s/keep.png", dir);
    write_text("keep.png", "precious");
    run r = run_cli(args, leaks);
    cases_run++;
    CHECK_MSG(!r.signaled, "%s: killed by signal %d\n%s", label, r.sig, r.err);
    CHECK_MSG(r.exited && r.code != 0 && r.code < 128, "%s: exit code %d, want 1..127\n%s", label, r.code, r.err);
    if (needle) CHECK_MSG(strstr(r.err, needle) != NULL, "%s: message lacks \"%s\":\n%s", label, needle, r.err);
    if (name) CHECK_MSG(strstr(r.err, name) != NULL, "%s: message does not name \"%s\":\n%s", label, name, r.err);
    static const char *const alarms[] = {"Sanitizer", "runtime error", "libpng", "Segmentation", "Aborted"};
    for (size_t i = 0; i < sizeof alarms / sizeof *alarms; ++i)
        CHECK_MSG(strstr(r.err, alarms[i]) == NULL, "%s: \"%s\" on stderr:\n%s", label, alarms[i], r.err);
    char *k = read_all(keep, NULL);
    CHECK_MSG(k && !strcmp(k, "precious"), "%s: the existing output file was changed", label);
    CHECK_MSG(!temp_left(), "%s: a temporary output file was left behind", label);
    /* The first line of the message, for the record (ctest -V). */
    char first[240];
    snprintf(first, sizeof first, "%s", r.err);
    char *nl = strchr(first, '\n');
    if (nl) *nl = '\0';
    printf("  %-34s exit %d: %s\n", label, r.code, first);
    free(k);
    free(r.err);
    free(r.out);
}

/* `check` on a material (no GPU), and `render` too when `render` is set: it loads the material
 * the same way and fails before the device, so it runs for a representative few, to keep the
 * test short under the sanitizers (each run of the binary costs a second or more there). */
static void material_case(const char *label, const char *file, const char *needle, bool render)
{
    char l[128];
    snprintf(l, sizeof l, "check: %s", label);
    expect_refusal(l, (const char *[]){"check", file, NULL}, needle, base(file), true);
    if (!render) return;
    snprintf(l, sizeof l, "render: %s", label);
    expect_refusal(l, (const char *[]){"render", file, "-o", path_of("keep.png"), "--size", "16x16", NULL}, needle,
                   base(file), true);
}

/* ---- material files ---- */

static void test_materials(void)
{
    printf("material files\n");
    material_case("empty", write_text("empty.json", ""), "empty file", true);
    material_case("truncated", write_text("truncated.json", "{\"nacre\": 1, \"layers\": [{\"depth\": 0}, {\"dep"),
                  "unexpected end of file", false);
    /* 16 MiB + 1 byte, sparse. */
    const char *huge = path_of("huge.json");
    FILE *f = fopen(huge, "wb");
    if (f) fseek(f, 16L << 20, SEEK_SET), fputc(' ', f), fclose(f);
    material_case("huge (16 MiB + 1)", huge, "file too large", true);
    remove(huge);
    /* 200000 nested arrays. */
    size_t deep = 200000;
    char *t = malloc(2 * deep + 64);
    size_t n = (size_t)sprintf(t, "{\"nacre\": 1, \"layers\": [{\"blur\": ");
    memset(t + n, '[', deep), n += deep;
    memset(t + n, ']', deep), n += deep;
    n += (size_t)sprintf(t + n, "}]}");
    material_case("deeply nested", write_bytes("deep.json", t, n), "nesting too deep", false);
    free(t);
    material_case("non-UTF-8 in a string", write_text("latin1.json", "{\"nacre\": 1, \"name\": \"caf\xe9\", \"layers\": [{}]}"),
                  "invalid UTF-8", false);
    material_case("non-UTF-8 outside strings", write_text("binary.json", "{\"nacre\": 1, \xff\xfe: 2}"), "byte 0xff", false);
    const char *d = path_of("a_directory.json");
    mkdir(d, 0755);
    material_case("a directory", d, "directory", true);
    material_case("wrong type", write_text("types.json", "{\"nacre\": 1, \"layers\": [{}, {\"depth\": \"2\"}]}"),
                  "expected a number, got a string", false);
    material_case("NaN", write_text("nan.json", "{\"nacre\": 1, \"layers\": [{\"opacity\": NaN}]}"), "no NaN", true);
    material_case("Infinity", write_text("inf.json", "{\"nacre\": 1, \"ambient\": -Infinity, \"layers\": [{}]}"),
                  "no NaN or Infinity", false);
    material_case("1e400", write_text("big_number.json", "{\"nacre\": 1, \"layers\": [{}, {\"depth\": 1e400}]}"),
                  "number out of range", false);
    /* A million layers: 3 MB of "{}," */
    size_t count = 1000000;
    t = malloc(3 * count + 64);
    n = (size_t)sprintf(t, "{\"nacre\": 1, \"layers\": [");
    for (size_t i = 0; i < count; i++) memcpy(t + n, "{},", 3), n += 3;
    t[n - 1] = ']';
    t[n++] = '}';
    material_case("a million layers", write_bytes("million.json", t, n), "too many layers: 1000000", true);
    free(t);
    material_case("missing texture", write_text("missing_tex.json", "{\"nacre\": 1, \"layers\": [{\"base\": \"nope.png\"}]}"),
                  "cannot read texture \"nope.png\"", true);
    /* Paths through "..": allowed; a missing one is reported as written. */
    material_case("texture outside via ..",
                  write_text("dotdot_missing.json",
                             "{\"nacre\": 1, \"layers\": [{\"normal\": \"../../no/such/dir/n.png\"}]}"),
                  "cannot read texture \"../../no/such/dir/n.png\"", false);
    material_case("texture is a directory",
                  write_text("tex_dir.json", "{\"nacre\": 1, \"layers\": [{\"base\": \"a_directory.json\"}]}"),
                  "a_directory.json", false);
    material_case("texture is a device",
                  write_text("tex_dev.json", "{\"nacre\": 1, \"layers\": [{\"base\": \"/dev/zero\"}]}"),
                  "not a regular file", false);
    const char *fifo = path_of("fifo.json");
    remove(fifo);
    if (mkfifo(fifo, 0644) == 0) material_case("a FIFO", fifo, "not a regular file", true);
    if (geteuid() != 0) { /* root reads anything */
        const char *locked = write_text("locked.json", "{\"nacre\": 1, \"layers\": [{}]}");
        chmod(locked, 0);
        material_case("unreadable", locked, "Permission denied", false);
        chmod(locked, 0644);
    }
}

/* A texture with a fine header and broken pixels passes `check` (headers only) and must fail at
 * render, inside the renderer: the message names the texture. */
static void texture_cases(void)
{
    printf("textures\n");
    uint8_t buf[1 << 16], raw[4096], z[8192];
    /* a valid 8x8: rows of filter byte 0 and 8 RGBA pixels */
    for (int y = 0; y < 8; y++) {
        raw[y * 33] = 0;
        for (int x = 0; x < 32; x++) raw[y * 33 + 1 + x] = (uint8_t)(x * 8 + y);
    }
    uint32_t zn = zstored(z, raw, 8 * 33);
    size_t n = png(buf, 8, 8, z, zn);
    write_bytes("ok.png", buf, n);
    typedef struct tex_case {
        const char *label, *file, *needle;
        bool header_ok; /* `check` accepts it (the header is fine): only render fails */
    } tex_case;
    tex_case cases[16];
    int nc = 0;
    /* The paths are copied: path_of's ring is reused by every run. */
#define TEX(l, f, nd, h) (cases[nc++] = (tex_case){l, strdup(f), nd, h})
    TEX("zero-sized", write_bytes("zero.png", "", 0), "zero.png", false);
    TEX("truncated", write_bytes("truncated.png", buf, n / 2), "truncated PNG", true);
    size_t m = png(buf, 65536, 65536, z, zn);
    TEX("header claims 65536x65536", write_bytes("huge_65536.png", buf, m), "65536x65536", false);
    m = png(buf, 0x7fffffff, 0x7fffffff, z, zn);
    TEX("header claims 2^31-1 square", write_bytes("huge_2g.png", buf, m), "at most 16384", false);
    /* 8192 x 8192 is within the limits (the decoded-pixel cap's default included); the 8 rows of
     * data are not. */
    m = png(buf, 8192, 8192, z, zn);
    TEX("8192x8192, 8 rows of data", write_bytes("short_8k.png", buf, m), "rows", true);
    /* 16384 x 16384 is within the side limits, not the decoded-pixel cap: refused on the header. */
    m = png(buf, 16384, 16384, z, zn);
    TEX("16384x16384, over the decoded cap", write_bytes("short_16k.png", buf, m), "NACRE_MAX_DECODED_BYTES", false);
    /* Valid CRCs, corrupt deflate stream. */
    uint8_t bad[64] = {0x78, 0x9c};
    for (int i = 2; i < 64; i++) bad[i] = (uint8_t)(i * 37);
    m = png(buf, 8, 8, bad, 64);
    TEX("corrupt image data", write_bytes("bad_deflate.png", buf, m), "compressed image data", true);
    /* A bad filter byte on row 3. */
    raw[3 * 33] = 9;
    m = png(buf, 8, 8, z, zstored(z, raw, 8 * 33));
    raw[3 * 33] = 0;
    TEX("bad row filter", write_bytes("bad_filter.png", buf, m), "filter", true);
    /* CRC mismatch. */
    n = png(buf, 8, 8, z, zstored(z, raw, 8 * 33));
    buf[50] ^= 0x10; /* inside the IDAT data */
    TEX("bit flip", write_bytes("bitflip.png", buf, n), "CRC", true);
    TEX("not an image", write_text("text.png", "this is not a PNG file\n"), "text.png", false);
    TEX("unknown format", write_text("image.xyz", "P7\nWIDTH 4\n"), "image.xyz", false);
    TEX("PDF", write_text("doc.pdf", "%PDF-1.4\n%\xe2\xe3\xcf\xd3\n1 0 obj\n"), "doc.pdf", false);
    /* An EXR whose attribute claims 2 GB (the fuzzer's find: OpenEXR allocated it). */
    static const uint8_t exr[] = {0x76, 0x2f, 0x31, 0x01, 0x02, 0, 0, 0, 'c', 'a', 'p', 'D', 'a', 't', 'e', 0,
                                  's',  't',  'r',  'i',  'n', 'g', 0, 0x7e, 0x7e, 0x7e, 0x7e, 'x', 'y'};
    TEX("EXR attribute claims 2 GB", write_bytes("huge_attr.exr", exr, sizeof exr), "corrupt EXR", false);
#undef TEX
    for (int i = 0; i < nc; i++) {
        char json[2300], name[64], l[128];
        snprintf(name, sizeof name, "tex_%d.json", i);
        /* The hostile file first: loading it fails before the good one is resized to the
         * size the hostile header claims. */
        snprintf(json, sizeof json, "{\"nacre\": 1, \"layers\": [{\"base\": \"%s\"}, {\"depth\": 1, \"base\": \"ok.png\"}]}",
                 base(cases[i].file));
        const char *mat = write_text(name, json);
        if (dump) continue;
        snprintf(l, sizeof l, "check: %s", cases[i].label);
        if (cases[i].header_ok) {
            run r = run_cli((const char *[]){"check", mat, NULL}, true);
            CHECK_MSG(r.exited && r.code == 0, "%s: check should accept the header, exit %d\n%s", l, r.code, r.err);
            free(r.err), free(r.out);
        } else {
            expect_refusal(l, (const char *[]){"check", mat, NULL}, cases[i].needle, base(cases[i].file), true);
        }
        snprintf(l, sizeof l, "render: %s", cases[i].label);
        /* A texture that passes the material check fails inside the renderer, after the device;
         * of the others (refused with the material, as for `check`), two representatives. */
        if (cases[i].header_ok || strstr(cases[i].label, "65536") || strstr(cases[i].label, "EXR"))
            expect_refusal(l, (const char *[]){"render", mat, "-o", path_of("keep.png"), "--size", "16x16", NULL},
                           cases[i].needle, base(cases[i].file), !cases[i].header_ok);
        /* The same file straight through the API: header and pixels. */
        char msg[1024] = "";
        int w, h, c;
        uint8_t *px = NULL;
        int bad_info = nacre_io_image_info(cases[i].file, &w, &h, &c, msg, sizeof msg) != 0;
        if (!bad_info) bad_info = nacre_io_image_load_rgba8(cases[i].file, 0, 0, &px, &w, &h, msg, sizeof msg) != 0;
        CHECK_MSG(bad_info && px == NULL, "%s: the API read it", cases[i].label);
        CHECK_MSG(strstr(msg, cases[i].needle) != NULL, "%s: API message \"%s\" lacks \"%s\"", cases[i].label, msg,
                  cases[i].needle);
        free(px);
        nacre_image img;
        nacre_error err = {0};
        CHECK(nacre_image_read(cases[i].file, &img, &err) == NACRE_ERROR_IO && img.rgba == NULL);
    }
    for (int i = 0; i < nc; i++) free((char *)cases[i].file);
    if (dump) return;
    /* The good texture, reached through "..": allowed. */
    char json[512];
    mkdir(path_of("sub"), 0755);
    snprintf(json, sizeof json, "{\"nacre\": 1, \"layers\": [{\"base\": \"../ok.png\"}]}");
    const char *mat = write_text("sub/dotdot.json", json);
    run r = run_cli((const char *[]){"check", mat, NULL}, true);
    CHECK_MSG(r.exited && r.code == 0, "a texture through .. should be allowed: exit %d\n%s", r.code, r.err);
    free(r.err), free(r.out);
}

/* ---- glTF through the CLI (tests/test_mesh.c covers the loader's API in depth) ---- */

static const char B64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

static void base64(const uint8_t *d, size_t n, char *out)
{
    size_t o = 0;
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)d[i] << 16 | (i + 1 < n ? (uint32_t)d[i + 1] << 8 : 0) | (i + 2 < n ? d[i + 2] : 0);
        out[o++] = B64[v >> 18 & 63], out[o++] = B64[v >> 12 & 63];
        out[o++] = i + 1 < n ? B64[v >> 6 & 63] : '=';
        out[o++] = i + 2 < n ? B64[v & 63] : '=';
    }
    out[o] = '\0';
}

/* One triangle: positions (36 bytes), UVs (24), u16 indices (6 + 2 pad) = 68 bytes. */
static size_t triangle_bin(uint8_t *b, bool nan_pos, uint16_t last_index)
{
    float p[9] = {0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0}, uv[6] = {0, 1, 1, 1, 0, 0};
    if (nan_pos) p[4] = NAN;
    uint16_t idx[4] = {0, 1, last_index, 0};
    memcpy(b, p, 36), memcpy(b + 36, uv, 24), memcpy(b + 60, idx, 8);
    return 68;
}

static const char *gltf(const char *name, const char *buffer_json, bool uv, int bin_len)
{
    char j[4096];
    snprintf(j, sizeof j,
             "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0%s},"
             " \"indices\": 2}]}], \"nodes\": [{\"mesh\": 0}], \"scenes\": [{\"nodes\": [0]}], \"scene\": 0,"
             " \"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"count\": 3, \"type\": \"VEC3\"},"
             " {\"bufferView\": 1, \"componentType\": 5126, \"count\": 3, \"type\": \"VEC2\"},"
             " {\"bufferView\": 2, \"componentType\": 5123, \"count\": 3, \"type\": \"SCALAR\"}],"
             " \"bufferViews\": [{\"buffer\": 0, \"byteLength\": 36}, {\"buffer\": 0, \"byteOffset\": 36, \"byteLength\": 24},"
             " {\"buffer\": 0, \"byteOffset\": 60, \"byteLength\": 6}],"
             " \"buffers\": [{\"byteLength\": %d%s}]}",
             uv ? ", \"TEXCOORD_0\": 1" : "", bin_len, buffer_json);
    return write_text(name, j);
}

static const char *embedded(const char *name, bool nan_pos, uint16_t last, bool uv)
{
    uint8_t b[68];
    char b64[128], json[200];
    base64(b, triangle_bin(b, nan_pos, last), b64);
    snprintf(json, sizeof json, ", \"uri\": \"data:application/octet-stream;base64,%s\"", b64);
    return gltf(name, json, uv, 68);
}

static void mesh_case(const char *label, const char *file, const char *needle)
{
    char l[128];
    snprintf(l, sizeof l, "mesh: %s", label);
    expect_refusal(l,
                   (const char *[]){"render", nt_src("materials/heart.json"), "--mesh", file, "-o", path_of("keep.png"),
                                    "--size", "16x16", NULL},
                   needle, base(file), true);
}

static void test_meshes(void)
{
    printf("glTF meshes\n");
    const char *ok = embedded("ok.gltf", false, 2, true);
    /* no TEXCOORD_0 is not hostile: the loader makes UV0 (issue 26; test_gltf_geometry) */
    {
        nacre_mesh *m = NULL;
        nacre_error err = {0};
        CHECK_MSG(nacre_mesh_load(embedded("no_uv.gltf", false, 2, false), &m, &err) == NACRE_OK, "no UV0: %s", err.message);
        CHECK(m && m->uv0_generated);
        nacre_mesh_destroy(m);
    }
    mesh_case("index out of range", embedded("bad_index.gltf", false, 7, true), "out of range");
    mesh_case("NaN position", embedded("nan.gltf", true, 2, true), "finite");
    mesh_case("missing buffer", gltf("missing_buffer.gltf", ", \"uri\": \"no_such.bin\"", true, 68), "no_such.bin");
    uint8_t b[68];
    triangle_bin(b, false, 2);
    write_bytes("short.bin", b, 40);
    mesh_case("short buffer", gltf("short_buffer.gltf", ", \"uri\": \"short.bin\"", true, 68), "short_buffer.gltf");
    mesh_case("buffer is a device", gltf("dev_buffer.gltf", ", \"uri\": \"/dev/zero\"", true, 68), "dev_buffer.gltf");
    const char *fifo = path_of("fifo.bin");
    remove(fifo);
    if (mkfifo(fifo, 0644) == 0)
        mesh_case("buffer is a FIFO", gltf("fifo_buffer.gltf", ", \"uri\": \"fifo.bin\"", true, 68), "not a regular file");
    /* .glb: a header length that disagrees with the file, both ways. */
    char *json = read_all(ok, NULL);
    if (json) {
        /* The same mesh as a .glb with the buffer in the BIN chunk. */
        char *u = strstr(json, ", \"uri\"");
        if (u) strcpy(u, "}]}");
        size_t jl = strlen(json), jp = (4 - jl % 4) % 4, total = 12 + 8 + jl + jp + 8 + 68;
        uint8_t *g = calloc(1, total);
        uint32_t v;
        memcpy(g, "glTF", 4), v = 2, memcpy(g + 4, &v, 4);
        v = (uint32_t)(jl + jp), memcpy(g + 12, &v, 4), memcpy(g + 16, "JSON", 4);
        memcpy(g + 20, json, jl), memset(g + 20 + jl, ' ', jp);
        v = 68, memcpy(g + 20 + jl + jp, &v, 4), memcpy(g + 24 + jl + jp, "BIN\0", 4);
        triangle_bin(g + 28 + jl + jp, false, 2);
        v = (uint32_t)total + 100, memcpy(g + 8, &v, 4);
        mesh_case(".glb length too long", write_bytes("long.glb", g, total), "header says");
        v = (uint32_t)total - 8, memcpy(g + 8, &v, 4);
        mesh_case(".glb length too short", write_bytes("short.glb", g, total), "header says");
        v = (uint32_t)total, memcpy(g + 8, &v, 4);
        mesh_case(".glb cut off", write_bytes("cut.glb", g, total - 30), "header says");
        free(g);
        free(json);
    }
    mesh_case("not glTF", write_text("garbage.gltf", "\x89PNG not json"), "not a valid glTF");
    mesh_case("missing file", path_of("no_such_mesh.gltf"), "no_such_mesh.gltf");
}

/* The API for materials: nothing that loads may leak or crash (this process keeps leak
 * checking under ASan), and out-of-range values from memory are caught by the renderer (GPU
 * tests: test_stability_extreme). */
static void test_api(void)
{
    static const char *const files[] = {"empty.json", "truncated.json", "deep.json", "latin1.json", "million.json",
                                        "missing_tex.json", "tex_dev.json", "fifo.json", "a_directory.json"};
    for (size_t i = 0; i < sizeof files / sizeof *files; ++i) {
        nacre_material *m = (nacre_material *)1;
        nacre_error err = {0};
        nacre_result r = nacre_material_load(path_of(files[i]), &m, &err);
        CHECK_MSG(r != NACRE_OK && m == NULL, "%s: loaded", files[i]);
        CHECK_STR_CONTAINS(err.message, files[i]);
    }
    static const char *const meshes[] = {"bad_index.gltf", "nan.gltf", "missing_buffer.gltf",
                                         "short_buffer.gltf", "dev_buffer.gltf", "fifo_buffer.gltf", "long.glb",
                                         "short.glb", "cut.glb"};
    for (size_t i = 0; i < sizeof meshes / sizeof *meshes; ++i) {
        nacre_mesh *m = (nacre_mesh *)1;
        nacre_error err = {0};
        nacre_result r = nacre_mesh_load(path_of(meshes[i]), &m, &err);
        CHECK_MSG(r != NACRE_OK && m == NULL, "%s: loaded", meshes[i]);
        CHECK_STR_CONTAINS(err.message, meshes[i]);
    }
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_stability_hostile");
    if (argc >= 3 && !strcmp(argv[1], "--dump")) {
        dump = argv[2];
        mkdir(dump, 0755);
        texture_cases();
        return 0;
    }
    if (argc < 2) {
        fprintf(stderr, "usage: test_stability_hostile NACRE_BINARY [-l | -t CASE] | --dump DIR\n");
        return 2;
    }
    nacre_bin = argv[1];
    const char *bin = getenv("NACRE_BINARY_DIR");
    snprintf(dir, sizeof dir, "%s/test-scratch", bin ? bin : "/tmp");
    mkdir(dir, 0755);
    snprintf(dir + strlen(dir), sizeof dir - strlen(dir), "/hostile");
    mkdir(dir, 0755);
    NT_RUN(test_materials);
    NT_RUN(texture_cases);
    NT_RUN(test_meshes);
    NT_RUN(test_api);
    printf("%d hostile runs of %s\n", cases_run, nacre_bin);
    return nt_finish("test_stability_hostile");
}
