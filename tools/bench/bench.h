/* nacre bench internals: the sweep's settings, one measured point, the reference cache, the
 * error metrics, the fetch model, the analysis (Pareto fronts, targets) and the outputs.
 * Each .c file in tools/bench/ has one of these jobs; cli_bench.c drives them. */
#ifndef NACRE_BENCH_INTERNAL_H
#define NACRE_BENCH_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "nacre/bench.h"
#include "nacre/nacre.h"
#include "phys/phys.h"

/* ---- one point of the sweep ------------------------------------------------------------ */
typedef enum bench_group {
    BENCH_GRID = 0,   /* mode x taps x light-map size on a sample material */
    BENCH_KNOB,       /* one other knob (path, precision) changed from the material's own settings */
    BENCH_FAMILY,     /* the generated 1..64-layer family */
    BENCH_GROUP_COUNT
} bench_group;

typedef struct bench_setting {
    bench_group group;
    int material;                 /* index into the sweep's materials; -1 for the family */
    int family_layers;            /* > 0 for the family */
    nacre_lighting lighting;
    int taps, lm_size;            /* lm_size 0 in the optimized modes (no light maps) */
    int size;                     /* square image, pixels per side */
    nacre_shading_path path;      /* resolved: FRAGMENT or COMPUTE */
    nacre_lightmap_precision precision;
    nacre_base_blur base_blur;    /* the inner base maps' blur: the file's, or "pyramid" */
    bool is_own;                  /* the material file's own settings (half, auto path) */
    bool is_highest;              /* lightmap, 64 taps, largest light map, rgba32f */
} bench_setting;

typedef struct bench_point {
    bench_setting set;
    char material[64];
    int layers;
    /* GPU ms, medians over the timed frames (fixed light, camera moving by +-0.5 degrees). */
    int frames;
    double frame_ms, composite_ms, gbuffer_ms;
    /* Light maps: the passes of the first frame (cold: includes lavapipe's shader JIT), and
     * the medians over frames with the light moving every frame (warm). */
    double lm_first_ms, lm_ms, lm_raster_ms, dilate_ms, propagate_ms;
    double moving_frame_ms;       /* whole frame with the light moving (= frame_ms without light maps) */
    int moving_frames;
    int steady_lm_updates;        /* light-map recomputations during the timed frames (should be 0) */
    /* Error against the reference of the same view. */
    double rmse, psnr_db, ssim, max_abs;
    /* --phys (NaN without): this image, and nacre ref's (the model error), against the physical
     * reference of the same view (tools/phys: Cycles on the scene the material stands for). */
    double phys_rmse, phys_psnr_db, model_rmse, model_psnr_db;
    /* Memory and the fetch model; env_bytes and shadow_bytes: the targets named env-* and
     * shadow-* among target_bytes (0 where a frame needs none: the leave-out). */
    uint64_t target_bytes, texture_bytes, env_bytes, shadow_bytes;
    double covered_pixels;
    double fetch8_pp, fetch16_pp;        /* composite bilinear fetches per covered pixel, by format */
    double composite_fetch_min_ms;       /* covered pixels x fetches / peak */
    double composite_share;              /* composite_fetch_min_ms / composite_ms */
    double propagate_fetches8, propagate_fetches16; /* per light-map update */
    double propagate_fetch_min_ms, propagate_share;
    bool pareto;
    double wall_s;                       /* host seconds for the whole point (creation included) */
    bool ok;                             /* measured (false: failed, with the message in note) */
    char note[160];
} bench_point;

/* ---- the sweep's inputs ---------------------------------------------------------------- */
#define BENCH_MAX_MATERIALS 16
#define BENCH_MAX_SIZES 8

/* An environment light for the measured frames (--env compare: cli_bench_env.c). Its SH terms
 * are projected on the CPU from the prefiltered map's level 0 (the viewer's slider path), outside
 * the GPU times; with `turn` the moving frames turn it by 7 degrees a frame instead of the light. */
typedef struct bench_env {
    const nacre_env_specular *specular;
    float intensity, rotation_deg;
    bool turn;
} bench_env;

typedef struct bench_view {
    float yaw, pitch;             /* camera, degrees */
    float light_yaw, light_pitch; /* directional light, degrees */
    nacre_light_shadows shadows;  /* --shadows: its shadow maps (default: on) */
    const bench_env *env;         /* NULL: none (the sweep's points) */
} bench_view;

typedef struct bench_config {
    bool quick;
    const char *out_dir;
    const char *mesh;
    int material_count;
    const char *materials[BENCH_MAX_MATERIALS];
    int size_count;
    int sizes[BENCH_MAX_SIZES];
    int main_size;                /* the size of the full grid (the others get a reduced one) */
    int frames, warmup, moving_frames;
    bool family, grid, plots, peak_only;
    int peak_size, peak_repeats;
    double ref_tolerance;
    int ref_lightmap_size;        /* 0: nacre ref's default; -1: 512, or 8192 / layers if less (>= 256) */
    double ref_budget_s;          /* a reference projected to take longer is not rendered */
    bench_view view;
    nacre_shading_path auto_path; /* what NACRE_PATH_AUTO picks on this device */
    int shard, shard_count;       /* --shard K/N (K from 1); shard_count 0: the whole plan */
    /* --phys: a physical reference per grid material and size, cached under <out>/phys. */
    bool phys;
    phys_medium phys_medium;      /* none: vacuum between the sheets */
    double phys_tolerance;
    int phys_max_samples;
    const char *blender;          /* NULL: $NACRE_BLENDER, else blender on PATH */
} bench_config;

/* plan.c: the points of the sweep, in the order they run. Returns the count; *out is malloc'd. */
int bench_plan(const bench_config *cfg, nacre_material *const *materials, bench_setting **out);
/* Short description of a setting for progress and messages. */
void bench_setting_label(const bench_setting *s, const char *material, char *buf, size_t len);

/* shard.c: --shard K/N and the manifest DIR/shard.txt that merging checks. The split is
 * round-robin over the plan order: shard K (from 1) of N measures points K-1, K-1+N, ... */
#define BENCH_SHARD_MANIFEST "shard.txt"
#define BENCH_OPTIONS_LEN 2048
typedef struct bench_shard_info {
    int shard, count;               /* K of N */
    int total;                      /* points in the whole plan */
    uint64_t plan;                  /* bench_plan_id */
    char device[128];
    char options[BENCH_OPTIONS_LEN]; /* bench_options_string */
} bench_shard_info;
/* Keeps shard k's points of plan (in place, in plan order); returns their count. */
int bench_shard_select(bench_setting *plan, int n, int k, int count);
/* Points in shard k of count over a plan of total points. */
int bench_shard_size(int k, int count, int total);
/* The options that change what a point measures, as "name=value ..." (out_dir, device and
 * plots left out: the first two differ between shards, the last changes no value). */
void bench_options_string(const bench_config *cfg, char *buf, size_t len);
/* Identity of the whole plan: the options, the mesh and material files' bytes and every point. */
uint64_t bench_plan_id(const bench_config *cfg, const bench_setting *plan, int n, nacre_material *const *materials);
bool bench_write_shard(const char *dir, const bench_shard_info *s);
/* False, with the reason in msg, when DIR/shard.txt is missing or malformed. */
bool bench_read_shard(const char *dir, bench_shard_info *s, char *msg, size_t len);

/* family.c: the generated N-layer material (materials/textures/ maps, 0.15 mm apart). */
nacre_material *bench_family_create(int layers, const char *textures_dir);

/* fetches.c: bilinear fetches the shaders issue (docs/performance.md gives the formula). */
typedef struct bench_fetches { double rgba8, rgba16f; } bench_fetches;
/* Per covered pixel of the composite, with every layer evaluated (no early exit). */
bench_fetches bench_composite_fetches(const nacre_material *m);
/* Per light-map update, the propagation passes (texels x taps x (light map + opacity)).
 * density: the mesh's mean metres per UV (u, v), which sets the Gaussian and pyramid propagations' reads;
 * NULL: its cap. The disc's count does not depend on it. */
bench_fetches bench_propagate_fetches(const nacre_material *m, bool stretch, const float density[2]);
/* ms the fetches take at the peak rates (fetches per second for rgba8 and rgba16f). */
double bench_fetch_ms(bench_fetches f, double pixels, double peak8, double peak16);
/* The peak that shares are quoted against: the best pattern's rate for a stage and format (NaN
 * when none was measured), and that of the stage a shading path composites in. */
double bench_peak_best(const nacre_peak_result *peak, nacre_peak_stage s, nacre_peak_format f);
double bench_peak_rate(const nacre_peak_result *peak, nacre_shading_path path, nacre_peak_format f);

/* metrics.c: errors against a reference over the pixels either image covers (alpha > 0).
 * Beside the linear RMSE, what separates level from structure (issue 23 point 5): each
 * channel's gain (the factor on the test image that fits the reference best, least squares)
 * and the RMSE left after it; and two on the display image (both tone-mapped as nacre render
 * does by default, Khronos PBR Neutral at exposure 0): the PSNR of its sRGB encoding and the
 * mean CIEDE2000 difference. */
typedef struct bench_error {
    double rmse, psnr_db, ssim, max_abs;
    double gain[3], rmse_gain, psnr_srgb_db, de2000;
    long covered;
} bench_error;
/* SSIM on sRGB-encoded luminance with an 11x11 Gaussian window (sigma 1.5), averaged over
 * the windows centred on covered pixels; PSNR = 20 log10(1 / RMSE), at most 200 dB. */
bool bench_compare(const nacre_image *test, const nacre_image *ref, bench_error *out);
double bench_ssim_luma(const float *a, const float *b, const unsigned char *mask, int w, int h);
/* ciede2000.c: CIEDE2000 between two CIELAB colours (Sharma, Wu and Dalal 2005; kL = kC = kH =
 * 1), and CIELAB (D65) of a display-referred linear sRGB colour. */
double bench_ciede2000(const double lab1[3], const double lab2[3]);
void bench_linear_srgb_to_lab(const double rgb[3], double lab[3]);

/* reference.c: the converged CPU reference of a material (its lighting forced to the full
 * light-map model), cached as EXR under <out>/ref/ by a key of every input. */
typedef bool (*bench_ref_progress)(void *user, double fraction);
typedef struct bench_ref_info {
    bool cached, skipped;   /* skipped: projected over cfg->ref_budget_s (out is empty) */
    double seconds;         /* render time (0 when cached) */
    int lightmap_size;      /* the reference's light maps */
} bench_ref_info;
/* estimate_s: the expected render time if known (else 0); over the budget, it is not tried. */
nacre_result bench_reference(const bench_config *cfg, const nacre_material *m, const char *name,
                             const nacre_mesh *mesh, int size, double estimate_s, bench_ref_progress progress,
                             void *user, nacre_image *out, bench_ref_info *info, nacre_error *err);
const char *bench_reference_kind(void); /* "nacre-ref" */
/* The frame every reference and the measured frame are drawn at: cfg's view and light. */
nacre_frame_desc bench_view_frame(const bench_view *v);

/* physical.c (--phys): the physical reference of a view, through tools/phys. */
typedef struct bench_phys_info {
    bool cached;
    int samples;
    double change, seconds; /* the last doubling's RMS change; Blender's time (when rendered) */
} bench_phys_info;
typedef void (*bench_phys_progress)(void *user, int samples, double change, double seconds);
/* Before anything is measured: every grid material's physical scene can be made on this mesh
 * (flat, no glTF maps) and Blender is there. false with the reason in err. */
bool bench_phys_check(const bench_config *cfg, nacre_material *const *materials, const nacre_mesh *mesh,
                      nacre_error *err);
/* The converged physical reference of m at size x size, from <out>/phys when cached. */
nacre_result bench_phys_reference(const bench_config *cfg, const nacre_material *m, const nacre_mesh *mesh, int size,
                                  bench_phys_progress progress, void *user, nacre_image *out, bench_phys_info *info,
                                  nacre_error *err);

/* measure.c: one point on the GPU. `image` receives the frame at the reference view. */
nacre_result bench_measure(nacre_context *ctx, nacre_material *m, const nacre_mesh *mesh,
                           const bench_setting *s, const bench_config *cfg, bench_point *out,
                           nacre_image *image, nacre_error *err);

/* analysis.c: fronts, the recommended default, the layer sweep and the targets. */
void bench_mark_pareto(bench_point *pts, int n);
#define BENCH_MAX_REFS 64
typedef struct bench_ref_record {
    char name[64];
    int size;
    bench_ref_info info;
} bench_ref_record;

typedef struct bench_phys_record {
    char name[64];
    int size;
    bench_phys_info info;
} bench_phys_record;

typedef struct bench_run_info {
    const char *device;
    int ref_count;
    bench_ref_record refs[BENCH_MAX_REFS];
    int phys_count;
    bench_phys_record phys[BENCH_MAX_REFS]; /* --phys: the physical references */
    char load_before[64], load_after[64]; /* /proc/loadavg: other work on the machine skews times */
    nacre_peak_result peak_before, peak_after;  /* the two measurements (when have_after) */
    bool have_after;
    bool from_csv;                        /* re-analysed from an earlier run's CSV */
    int merged_shards;                    /* > 0: bench.csv was merged from this many shards */
    double wall_s;
} bench_run_info;
void bench_write_summary(FILE *f, const bench_config *cfg, const nacre_peak_result *peak,
                         const bench_point *pts, int n, const bench_run_info *run);

/* output.c: CSV (columns documented in docs/performance.md) and the peak table. */
extern const char *const BENCH_CSV_COLUMNS[];
int bench_csv_column_count(void);
bool bench_write_csv(const char *path, const bench_point *pts, int n);
bool bench_write_peak_csv(const char *path, const nacre_peak_result *peak);
/* Reads bench.csv back; material names (in order of appearance) go to names. Returns the
 * count, or -1 when the file is missing or its columns are not BENCH_CSV_COLUMNS. */
int bench_read_csv(const char *path, bench_point **out, char names[][64], int *name_count);
bool bench_read_peak_csv(const char *path, nacre_peak_result *peak);
void bench_print_peak(FILE *f, const nacre_peak_result *peak);
/* into takes other's rate wherever other's is higher: the device's limit as best observed. */
void bench_best_peak(nacre_peak_result *into, const nacre_peak_result *other);

/* plot.c: gnuplot scripts and PNGs; returns false (and says why in msg) when skipped. */
bool bench_plots(const char *out_dir, const bench_config *cfg, const bench_point *pts, int n, char *msg,
                 size_t msg_len);

/* progress.c: a one-line bar on stderr, only when stderr is a terminal. */
typedef struct bench_progress {
    bool tty;
    int total, done;
    double start_s, weight_total, weight_done;
    char label[128];
} bench_progress;
void bench_progress_init(bench_progress *p, int total, double weight_total);
void bench_progress_show(bench_progress *p, const char *label, double sub_fraction, double next_weight);
void bench_progress_step(bench_progress *p, double weight);
void bench_progress_end(bench_progress *p);

/* util.c: shared helpers. */
/* ---- the animated case (anim.c) ----------------------------------------------------------- */
#define BENCH_ANIM_MAX_FRAMES 240
typedef struct bench_anim_row {
    char material[64];
    int layers, size, frames;
    /* GPU ms, medians: held still (light maps reused), the light moving every frame, the mesh
     * posed every frame by the GPU's skin pass (moving_ms; skin_ms the pass alone) and by the
     * CPU with an upload (moving_cpu_ms); the CPU ms of a frame's pose: the palette (gpu_pose_ms)
     * or the whole pose with its upload (pose_ms). */
    double still_ms, light_ms, moving_ms, pose_ms;
    double moving_cpu_ms, skin_ms, gpu_pose_ms;
    uint32_t lightmap_updates;          /* over the renderer's life (warm-up, light and moving frames) */
    double t[BENCH_ANIM_MAX_FRAMES];    /* the moving frames' clip times, s */
    double frame_ms[BENCH_ANIM_MAX_FRAMES]; /* and their GPU ms (posed on the GPU) */
} bench_anim_row;
/* Material m on `mesh` (the mesh of anim a), `frames` of each kind at size x size. The mesh is
 * left posed at the last frame. */
nacre_result bench_animated(nacre_context *ctx, nacre_material *m, nacre_mesh *mesh, nacre_anim *a, uint32_t clip,
                            int size, int frames, bench_anim_row *out, nacre_error *err);
/* plot.c: DIR/anim_frames.png from DIR/anim_frames.csv (the rows' frame times over the clip). */
bool bench_plot_anim(const char *out_dir, const bench_anim_row *rows, int n, char *msg, size_t msg_len);

double bench_median(double *v, int n); /* sorts v */
double bench_now_s(void);              /* nacre_now_ms in seconds */
nacre_result bench_fail(nacre_error *err, nacre_result code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* "nacre: MESSAGE" on stderr, as the nacre command prints its errors. */
void bench_say(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* FNV-1a, 64 bits: cache keys and the plan's identity. A missing file hashes as "nofile". */
#define BENCH_FNV_SEED 1469598103934665603ull
uint64_t bench_fnv(uint64_t h, const void *data, size_t n);
uint64_t bench_hash_file(uint64_t h, const char *path);

/* sweep.c: plan's n points in order into pts (materials mats, the layer family's 7 materials,
 * on mesh), each point's reference once per material and size (the physical one too with
 * --phys), its GPU frames and metrics, on a progress bar; the references' records in run,
 * *failed counting the points that failed (the sweep goes on). false after a message when the
 * sweep cannot go on. plan_total: the whole plan's points (a shard measures some of them). */
bool bench_sweep(nacre_context *ctx, const bench_config *cfg, const bench_setting *plan, int n,
                 nacre_material *const *mats, nacre_material *const *family, const nacre_mesh *mesh, const char *device,
                 int plan_total, bench_point *pts, bench_run_info *run, int *failed);
/* The shares of the peak fetch rate, once the peak is known (measured before and after the
 * sweep; the higher rate of each is the device's limit as best observed). */
void bench_apply_peak(bench_point *pts, int n, const nacre_peak_result *peak);

#endif
