/* The driver's pipeline cache on disk (nacre_context_desc.pipeline_cache_dir): a later run of
 * the viewer starts with the compiles of the last one. The file is nacre's header (a magic, the
 * payload's size and FNV-1a hash) over the driver's data, and the driver's own header is checked
 * against this device before the driver sees it: a truncated, corrupt or foreign file is ignored
 * with a warning (drivers need not survive bad data), never an error. */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "internal.h"
#include "nacre/util.h"

static const char MAGIC[8] = {'N', 'A', 'C', 'R', 'E', 'P', 'C', '1'};
enum { HEAD = 24, VK_HEAD = 16 + VK_UUID_SIZE }; /* magic, size, hash; Vulkan's header version one */
static const size_t MAX_BYTES = 256u << 20;

static uint64_t fnv1a(const uint8_t *p, size_t n)
{
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

static void warn(nacre_context *ctx, const char *fmt, ...)
{
    if (!ctx->log) return;
    char msg[640];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    ctx->log(ctx->log_user, NACRE_LOG_WARNING, msg);
}

static uint32_t u32_at(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static uint64_t u64_at(const uint8_t *p) { return (uint64_t)u32_at(p) | (uint64_t)u32_at(p + 4) << 32; }

static void put_u64(uint8_t *p, uint64_t v)
{
    for (int i = 0; i < 8; ++i) p[i] = (uint8_t)(v >> (8 * i));
}

/* Why the file's bytes cannot seed this device's cache, or NULL when they can. */
static const char *unusable(const nacre_context *ctx, const uint8_t *b, size_t n)
{
    if (n < HEAD || memcmp(b, MAGIC, sizeof MAGIC) != 0) return "not a nacre pipeline cache";
    uint64_t size = u64_at(b + 8);
    if (size != n - HEAD) return "truncated or padded";
    if (fnv1a(b + HEAD, (size_t)size) != u64_at(b + 16)) return "corrupt (its checksum differs)";
    const uint8_t *v = b + HEAD;
    if (size < VK_HEAD || u32_at(v) < VK_HEAD || u32_at(v) > size || u32_at(v + 4) != VK_PIPELINE_CACHE_HEADER_VERSION_ONE)
        return "no Vulkan pipeline cache header";
    if (u32_at(v + 8) != ctx->props.vendorID || u32_at(v + 12) != ctx->props.deviceID ||
        memcmp(v + 16, ctx->props.pipelineCacheUUID, VK_UUID_SIZE) != 0)
        return "made by another device or driver";
    return NULL;
}

/* Reads the whole file into *out (caller frees); false when it does not exist or is too large. */
static bool read_all(nacre_context *ctx, const char *path, uint8_t **out, size_t *len)
{
    *out = NULL, *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (errno != ENOENT) warn(ctx, "pipeline cache %s: ignored (%s)", path, strerror(errno));
        return false;
    }
    uint8_t *b = NULL;
    size_t n = 0;
    bool ok = fseek(f, 0, SEEK_END) == 0;
    long end = ok ? ftell(f) : -1;
    if (end < 0 || (size_t)end > MAX_BYTES || fseek(f, 0, SEEK_SET) != 0) ok = false;
    if (ok && (b = malloc(end > 0 ? (size_t)end : 1)) != NULL) n = fread(b, 1, (size_t)end, f);
    ok = ok && b && n == (size_t)end;
    fclose(f);
    if (!ok) {
        warn(ctx, "pipeline cache %s: ignored (unreadable or over %zu MB)", path, MAX_BYTES >> 20);
        free(b);
        return false;
    }
    *out = b, *len = n;
    return true;
}

nacre_result nacre_pipeline_cache_open(nacre_context *ctx, const char *dir, nacre_error *err)
{
    VkPipelineCacheCreateInfo pci = {.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
    uint8_t *file = NULL;
    if (dir && *dir) {
        char uuid[2 * VK_UUID_SIZE + 1];
        for (unsigned i = 0; i < VK_UUID_SIZE; ++i) snprintf(uuid + 2 * i, 3, "%02x", ctx->props.pipelineCacheUUID[i]);
        int w = snprintf(ctx->cache_path, sizeof ctx->cache_path, "%s/pipelines-%04x-%04x-%08x-%s.bin", dir,
                         ctx->props.vendorID, ctx->props.deviceID, ctx->props.driverVersion, uuid);
        if (w < 0 || (size_t)w >= sizeof ctx->cache_path) {
            warn(ctx, "pipeline cache folder %s: path too long, no cache file", dir);
            ctx->cache_path[0] = '\0';
        }
        size_t n = 0;
        if (ctx->cache_path[0] && read_all(ctx, ctx->cache_path, &file, &n)) {
            const char *why = unusable(ctx, file, n);
            if (why) warn(ctx, "pipeline cache %s: ignored (%s); it is rewritten on exit", ctx->cache_path, why);
            else pci.initialDataSize = n - HEAD, pci.pInitialData = file + HEAD;
        }
    }
    VkResult vr = vkCreatePipelineCache(ctx->device, &pci, NULL, &ctx->vk_cache);
    if (vr != VK_SUCCESS && pci.pInitialData) { /* the driver refused the data: start empty */
        warn(ctx, "pipeline cache %s: ignored (the driver refused it: %s)", ctx->cache_path, nacre_vk_result_name(vr));
        pci.initialDataSize = 0, pci.pInitialData = NULL;
        vr = vkCreatePipelineCache(ctx->device, &pci, NULL, &ctx->vk_cache);
    }
    ctx->cache_loaded = pci.initialDataSize;
    free(file);
    VK_TRY(err, vr);
    return NACRE_OK;
}

void nacre_pipeline_cache_save(nacre_context *ctx)
{
    if (!ctx->cache_path[0] || !ctx->vk_cache || !ctx->cache_built) return;
    size_t n = 0;
    if (vkGetPipelineCacheData(ctx->device, ctx->vk_cache, &n, NULL) != VK_SUCCESS || n == 0) return;
    uint8_t *b = malloc(HEAD + n);
    if (!b) return;
    if (vkGetPipelineCacheData(ctx->device, ctx->vk_cache, &n, b + HEAD) == VK_SUCCESS) {
        memcpy(b, MAGIC, sizeof MAGIC);
        put_u64(b + 8, n);
        put_u64(b + 16, fnv1a(b + HEAD, n));
        char dir[sizeof ctx->cache_path];
        snprintf(dir, sizeof dir, "%s", ctx->cache_path);
        char *slash = strrchr(dir, '/');
        if (slash) *slash = '\0';
        char why[512];
        if (slash && mkdir(dir, 0777) != 0 && errno != EEXIST)
            warn(ctx, "pipeline cache %s: not written (%s)", ctx->cache_path, strerror(errno));
        else if (!nacre_write_file_atomic(ctx->cache_path, "bin", b, HEAD + n, why, sizeof why))
            warn(ctx, "pipeline cache: not written (%s)", why);
    }
    free(b);
}

size_t nacre_context_pipeline_cache_loaded(const nacre_context *ctx) { return ctx ? ctx->cache_loaded : 0; }
