/* Statistics: passes with GPU times, targets with bytes, variants, textures; JSON output. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/util.h"
#include "renderer.h"

void nacre_stats_add_target(nacre_stats *s, const char *name, const nacre_gpu_image *img, const char *format)
{
    if (s->target_count >= NACRE_STATS_MAX_TARGETS) return;
    nacre_target_stats *t = &s->targets[s->target_count++];
    snprintf(t->name, sizeof t->name, "%s", name);
    snprintf(t->format, sizeof t->format, "%s", format);
    t->width = img->width, t->height = img->height, t->layers = img->layers, t->mips = img->mips;
    t->bytes = img->bytes;
}

void nacre_object_stats_add_target(nacre_object_stats *s, const char *name, const nacre_gpu_image *img,
                                   const char *format)
{
    if (s->target_count >= NACRE_STATS_MAX_OBJECT_TARGETS) return;
    nacre_target_stats *t = &s->targets[s->target_count++];
    snprintf(t->name, sizeof t->name, "%s", name);
    snprintf(t->format, sizeof t->format, "%s", format);
    t->width = img->width, t->height = img->height, t->layers = img->layers, t->mips = img->mips;
    t->bytes = img->bytes;
}

static int pass_index(nacre_pass_stats *passes, uint32_t *count, const char *name)
{
    for (uint32_t i = 0; i < *count; ++i)
        if (strcmp(passes[i].name, name) == 0) return (int)i;
    if (*count >= NACRE_STATS_MAX_PASSES) return -1;
    nacre_pass_stats *p = &passes[*count];
    memset(p, 0, sizeof *p);
    snprintf(p->name, sizeof p->name, "%s", name);
    return (int)(*count)++;
}

int nacre_stats_pass_index(nacre_stats *s, const char *name) { return pass_index(s->passes, &s->pass_count, name); }

int nacre_object_stats_pass_index(nacre_object_stats *s, const char *name)
{
    return pass_index(s->passes, &s->pass_count, name);
}

static void add_time(nacre_pass_stats *p, double ms)
{
    p->runs++;
    p->last_ms = ms;
    p->total_ms += ms;
}

nacre_result nacre_stats_collect(nacre_renderer *r, uint32_t slot, bool wait, nacre_error *err)
{
    if (!r->slot_pending[slot]) return NACRE_OK;
    uint64_t ts[2 * NACRE_STATS_MAX_PASSES];
    uint32_t q = 2 * r->slot_pass_count[slot];
    r->slot_pending[slot] = false;
    if (q > 0) {
        VkResult vr = vkGetQueryPoolResults(r->ctx->device, r->queries, slot * 2 * NACRE_STATS_MAX_PASSES, q, sizeof ts,
                                            ts, sizeof ts[0], VK_QUERY_RESULT_64_BIT | (wait ? VK_QUERY_RESULT_WAIT_BIT : 0));
        if (vr == VK_NOT_READY) return NACRE_OK; /* never submitted, or still running: that frame goes untimed */
        VK_TRY(err, vr);
    }
    nacre_stats *s = &r->stats;
    double frame_ms = 0, period = r->ctx->timestamp_period_ns;
    for (uint32_t i = 0; i < r->slot_pass_count[slot]; ++i) {
        const nacre_pass_slot *p = &r->slot_pass[slot][i];
        double ms = (double)(ts[2 * i + 1] - ts[2 * i]) * period * 1e-6;
        if (p->total >= 0) {
            add_time(&s->passes[p->total], ms);
            frame_ms += ms;
        }
        if (p->object >= 0 && p->object_pass >= 0) add_time(&r->object_stats[p->object].passes[p->object_pass], ms);
    }
    if (s->frames < NACRE_STATS_MAX_FRAMES) {
        s->frame_ms[s->frames] = frame_ms;
        s->cpu_frame_ms[s->frames] = r->slot_cpu_ms[slot];
    }
    s->frames++;
    s->validation_errors = r->ctx->validation_errors;
    return NACRE_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median_of(const double *v, uint32_t n)
{
    if (n == 0) return 0;
    double *tmp = malloc(n * sizeof *tmp);
    if (!tmp) return v[0];
    memcpy(tmp, v, n * sizeof *tmp);
    qsort(tmp, n, sizeof *tmp, cmp_double);
    double m = n % 2 ? tmp[n / 2] : 0.5 * (tmp[n / 2 - 1] + tmp[n / 2]);
    free(tmp);
    return m;
}

double nacre_stats_median_frame_ms(const nacre_stats *s)
{
    uint32_t n = s->frames < NACRE_STATS_MAX_FRAMES ? s->frames : NACRE_STATS_MAX_FRAMES;
    return median_of(s->frame_ms, n);
}

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; ++s) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

static void write_passes(FILE *f, const nacre_pass_stats *passes, uint32_t count, const char *indent)
{
    for (uint32_t i = 0; i < count; ++i) {
        const nacre_pass_stats *p = &passes[i];
        fprintf(f, "%s\n%s{\"name\": ", i ? "," : "", indent);
        json_str(f, p->name);
        fprintf(f, ", \"runs\": %u, \"last_gpu_ms\": %.6f, \"mean_gpu_ms\": %.6f}", p->runs, p->last_ms,
                p->runs ? p->total_ms / p->runs : 0.0);
    }
}

static void write_targets(FILE *f, const nacre_target_stats *targets, uint32_t count, const char *indent)
{
    for (uint32_t i = 0; i < count; ++i) {
        const nacre_target_stats *t = &targets[i];
        fprintf(f, "%s\n%s{\"name\": ", i ? "," : "", indent);
        json_str(f, t->name);
        fprintf(f, ", \"format\": ");
        json_str(f, t->format);
        fprintf(f, ", \"width\": %u, \"height\": %u, \"layers\": %u, \"bytes\": %llu}", t->width, t->height, t->layers,
                (unsigned long long)t->bytes);
    }
}

static void write_object(FILE *f, const nacre_object_stats *o, bool comma)
{
    fprintf(f, "%s\n    {\"name\": ", comma ? "," : "");
    json_str(f, o->name);
    fprintf(f, ", \"material\": ");
    json_str(f, o->material);
    fprintf(f, ", \"layers\": %d, \"lighting\": ", o->layer_count);
    json_str(f, o->lighting);
    fprintf(f, ", \"lightmap_size\": %d, \"lightmap_uv\": ", o->lightmap_size);
    json_str(f, o->lightmap_uv);
    fprintf(f, ", \"lightmap_coverage\": ");
    json_str(f, o->lightmap_coverage);
    fprintf(f, ", \"lightmap_updates\": %u, \"skin_bytes\": %llu,\n     \"passes\": [", o->lightmap_updates,
            (unsigned long long)o->skin_bytes);
    write_passes(f, o->passes, o->pass_count, "       ");
    fprintf(f, "],\n     \"render_targets\": [");
    write_targets(f, o->targets, o->target_count, "       ");
    fprintf(f, "],\n     \"pipelines\": [");
    for (uint32_t i = 0; i < o->pipeline_count; ++i) {
        fprintf(f, "%s\n       ", i ? "," : "");
        json_str(f, o->pipelines[i]);
    }
    fprintf(f, "]}");
}

nacre_result nacre_stats_write_json(const nacre_stats *s, const char *path, nacre_error *err)
{
    /* Written beside the target and renamed over it, so a failure never leaves a torn file. */
    nacre_atomic_file af;
    char msg[NACRE_ERROR_MESSAGE_MAX];
    if (!nacre_atomic_open(&af, path, msg, sizeof msg)) return NACRE_ERR(err, NACRE_ERROR_IO, "%s", msg);
    FILE *f = af.f;
    uint32_t n = s->frames < NACRE_STATS_MAX_FRAMES ? s->frames : NACRE_STATS_MAX_FRAMES;
    fprintf(f, "{\n  \"device\": ");
    json_str(f, s->device);
    fprintf(f, ",\n  \"device_type\": ");
    json_str(f, s->device_type);
    fprintf(f, ",\n  \"path\": ");
    json_str(f, s->path);
    fprintf(f, ",\n  \"lighting\": ");
    json_str(f, s->lighting);
    fprintf(f, ",\n  \"layers\": %d,\n  \"taps\": %d,\n  \"width\": %d,\n  \"height\": %d,\n", s->layer_count, s->taps,
            s->width, s->height);
    fprintf(f, "  \"samples\": %d,\n  \"environment\": \"%s\",\n", s->samples,
            s->environment_specular ? "sh9+prefiltered" : s->environment ? "sh9" : "none");
    fprintf(f, "  \"frames\": %u,\n  \"lightmap_updates\": %u,\n  \"texture_reads\": %u,\n", s->frames,
            s->lightmap_updates, s->texture_reads);
    fprintf(f, "  \"median_frame_gpu_ms\": %.6f,\n  \"median_frame_cpu_ms\": %.6f,\n", nacre_stats_median_frame_ms(s),
            median_of(s->cpu_frame_ms, n));
    fprintf(f, "  \"validation_errors\": %u,\n  \"passes\": [", s->validation_errors);
    write_passes(f, s->passes, s->pass_count, "    ");
    fprintf(f, "\n  ],\n  \"render_targets\": [");
    write_targets(f, s->targets, s->target_count, "    ");
    fprintf(f, "\n  ],\n  \"render_target_bytes\": %llu,\n  \"texture_bytes\": %llu,\n",
            (unsigned long long)s->target_bytes, (unsigned long long)s->texture_bytes);
    fprintf(f, "  \"pipelines\": [");
    for (uint32_t i = 0; i < s->pipeline_count; ++i) {
        fprintf(f, "%s\n    ", i ? "," : "");
        json_str(f, s->pipelines[i]);
    }
    fprintf(f, "\n  ],\n  \"textures\": [");
    for (uint32_t i = 0; i < s->texture_count; ++i) {
        fprintf(f, "%s\n    ", i ? "," : "");
        json_str(f, s->textures[i]);
    }
    fprintf(f, "\n  ],\n  \"pyramids\": [");
    for (uint32_t i = 0; i < s->pyramid_count; ++i) {
        fprintf(f, "%s\n    ", i ? "," : "");
        json_str(f, s->pyramids[i]);
    }
    fprintf(f, "\n  ],\n  \"frame_gpu_ms\": [");
    for (uint32_t i = 0; i < n; ++i) fprintf(f, "%s%.6f", i ? ", " : "", s->frame_ms[i]);
    fprintf(f, "],\n  \"objects\": [");
    for (uint32_t i = 0; i < s->object_count; ++i) write_object(f, &s->objects[i], i > 0);
    fprintf(f, "\n  ]\n}\n");
    if (!nacre_atomic_commit(&af, msg, sizeof msg)) return NACRE_ERR(err, NACRE_ERROR_IO, "%s", msg);
    return NACRE_OK;
}
