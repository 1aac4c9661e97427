/* --shard K/N: one share of the plan's points, and the manifest (DIR/shard.txt) with which
 * nacre bench --from DIR1 DIR2 ... checks that shards belong together before merging them.
 *
 * The split is round-robin over the plan order: the plan groups points by material and size
 * and orders them by cost within a group, so neighbours go to different shards and each shard
 * gets a like mix (each shard renders the references of the materials it touches). */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "nacre/util.h"

int bench_shard_select(bench_setting *plan, int n, int k, int count)
{
    int kept = 0;
    for (int i = k - 1; i < n; i += count) plan[kept++] = plan[i];
    return kept;
}

void bench_options_string(const bench_config *cfg, char *buf, size_t len)
{
    size_t at = 0;
#define PUT(...) (at += (size_t)snprintf(buf + at, at < len ? len - at : 0, __VA_ARGS__))
    PUT("quick=%d grid=%d family=%d mesh=%s materials=", cfg->quick, cfg->grid, cfg->family, cfg->mesh);
    for (int i = 0; i < cfg->material_count; ++i) PUT("%s%s", i ? "," : "", cfg->materials[i]);
    PUT(" sizes=");
    for (int i = 0; i < cfg->size_count; ++i) PUT("%s%d", i ? "," : "", cfg->sizes[i]);
    PUT(" main-size=%d frames=%d warmup=%d moving-frames=%d view=%g,%g light=%g,%g ref-tolerance=%g "
        "ref-lightmap-size=%d ref-budget=%g peak=%dx%d",
        cfg->main_size, cfg->frames, cfg->warmup, cfg->moving_frames, cfg->view.yaw, cfg->view.pitch,
        cfg->view.light_yaw, cfg->view.light_pitch, cfg->ref_tolerance, cfg->ref_lightmap_size, cfg->ref_budget_s,
        cfg->peak_size, cfg->peak_repeats);
    /* Only with --phys, so that the options of a run without it read as before. */
    if (cfg->phys) {
        char medium[PHYS_MEDIA_MAX * 120 + 8];
        phys_medium_text(&cfg->phys_medium, medium, sizeof medium);
        PUT(" phys=1 phys-medium=%s phys-tolerance=%g phys-max-samples=%d", medium, cfg->phys_tolerance,
            cfg->phys_max_samples);
    }
#undef PUT
    if (at >= len && len > 0) buf[len - 1] = '\0';
}

uint64_t bench_plan_id(const bench_config *cfg, const bench_setting *plan, int n, nacre_material *const *materials)
{
    char opts[BENCH_OPTIONS_LEN], label[192];
    bench_options_string(cfg, opts, sizeof opts);
    uint64_t h = bench_fnv(BENCH_FNV_SEED, opts, strlen(opts));
    /* The files' bytes: the same names with other contents measure something else. */
    if (!nacre_mesh_is_builtin(cfg->mesh)) h = bench_hash_file(h, cfg->mesh);
    for (int i = 0; i < cfg->material_count && cfg->grid; ++i)
        h = bench_hash_file(h, materials[i] ? materials[i]->path : NULL);
    for (int i = 0; i < n; ++i) {
        const bench_setting *s = &plan[i];
        int len = snprintf(label, sizeof label, "%d|%d|%d|%d|", s->group, s->family_layers, s->is_own, s->is_highest);
        bench_setting_label(s, s->material >= 0 && materials[s->material] ? materials[s->material]->name : "family",
                            label + len, sizeof label - (size_t)len);
        h = bench_fnv(h, label, strlen(label) + 1);
    }
    return h;
}

bool bench_write_shard(const char *dir, const bench_shard_info *s)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/" BENCH_SHARD_MANIFEST, dir);
    nacre_atomic_file af;
    if (!nacre_atomic_open(&af, path, NULL, 0)) return false;
    fprintf(af.f, "# nacre bench shard; merge all of them with nacre bench --from DIR1 DIR2 ... -o OUT\n");
    fprintf(af.f, "shard %d/%d\nplan %016" PRIx64 "\npoints %d\ndevice %s\noptions %s\n", s->shard, s->count, s->plan,
            s->total, s->device, s->options);
    return nacre_atomic_commit(&af, NULL, 0);
}

/* The value after "key " on a line of the manifest, newline removed; NULL if the key differs. */
static char *value_of(char *line, const char *key)
{
    size_t k = strlen(key);
    if (strncmp(line, key, k) || line[k] != ' ') return NULL;
    line[strcspn(line, "\n")] = '\0';
    return line + k + 1;
}

/* A value longer than its field is a damaged manifest, not one to truncate silently. */
static bool copy_value(char *dst, size_t size, const char *v)
{
    size_t n = strlen(v);
    if (n >= size) return false;
    memcpy(dst, v, n + 1);
    return true;
}

bool bench_read_shard(const char *dir, bench_shard_info *s, char *msg, size_t len)
{
    memset(s, 0, sizeof *s);
    char path[1200];
    snprintf(path, sizeof path, "%s/" BENCH_SHARD_MANIFEST, dir);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(msg, len, "%s is missing: %s is not the output of nacre bench --shard", path, dir);
        return false;
    }
    char line[BENCH_OPTIONS_LEN + 16], *v;
    bool have[5] = {false};
    while (fgets(line, sizeof line, f)) {
        if ((v = value_of(line, "shard"))) have[0] = sscanf(v, "%d/%d", &s->shard, &s->count) == 2;
        else if ((v = value_of(line, "plan"))) have[1] = sscanf(v, "%" SCNx64, &s->plan) == 1;
        else if ((v = value_of(line, "points"))) have[2] = sscanf(v, "%d", &s->total) == 1;
        else if ((v = value_of(line, "device"))) have[3] = copy_value(s->device, sizeof s->device, v);
        else if ((v = value_of(line, "options"))) have[4] = copy_value(s->options, sizeof s->options, v);
    }
    fclose(f);
    bool ok = true;
    for (int i = 0; i < 5; ++i) ok = ok && have[i];
    if (!ok || s->count < 1 || s->shard < 1 || s->shard > s->count || s->total < s->count) {
        snprintf(msg, len, "%s is not a valid shard manifest", path);
        return false;
    }
    return true;
}

int bench_shard_size(int k, int count, int total) { return k <= total ? (total - k) / count + 1 : 0; }
