/* What the rows of nacre/material_keys.def make beyond the parser (whose keys, ranges and
 * errors test_material covers): every GPU row's value reaches nacre_layer_params and its
 * GpuLayer slot unchanged (engine/params/params.c's generated copies), and every layer row's
 * summary column decides what its layer's summary line shows. The GPU layout itself is checked
 * against the compiled shaders by test_variant. */
#include <stdio.h>
#include <string.h>

#include "material_schema.h"
#include "nacre/mesh.h"
#include "params.h"
#include "testlib.h"

/* A value inside key k's range, in the stored space, different for every row and channel. */
static float inside(const schema_key *k, int row, int c, double metres)
{
    double f = 0.2 + 0.05 * row + 0.1 * c, x = f - (int)f;
    if (x < 0.01) x = 0.5; /* never the range's low end, which is many keys' default */
    return schema_to_stored(k, k->lo + (k->hi - k->lo) * x, metres);
}

static const schema_key *key_of(const char *name) { return schema_find(SCHEMA_LAYER, name); }

static void test_gpu_rows(void)
{
    nacre_material *m = nacre_material_create_default(2);
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    CHECK(m && nacre_mesh_create_builtin("plane", &mesh, &err) == NACRE_OK);
    if (!m || !mesh) goto done;
    nacre_layer *L = &m->layers[1];
    int n, gpu = 0;
    const schema_key *k = schema_group_keys(SCHEMA_LAYER, &n);
    for (int i = 0; i < n; i++) {
        if (k[i].gpu != SCHEMA_GPU) continue;
        gpu++;
        CHECK_MSG(k[i].type == SCHEMA_NUMBER || k[i].type == SCHEMA_OPACITY || k[i].type == SCHEMA_RGB ||
                      k[i].type == SCHEMA_GREY_RGB || k[i].type == SCHEMA_COLOUR_MAP,
                  "GPU row \"%s\" is not a number", k[i].key);
    }
    CHECK_MSG(gpu >= 6, "%d GPU rows", gpu);
    /* Through the rows' own macros, so each member is named as the shaders name it. */
#define SET_GPU_F1(f, key) L->f = inside(key_of(key), row, 0, m->unit_m);
#define SET_GPU_F3(f, key) for (int c = 0; c < 3; ++c) L->f[c] = inside(key_of(key), row, c, m->unit_m);
#define SET_GPU(shape, f, key) SET_GPU_##shape(f, key)
#define SET_NO_GPU(shape, f, key)
    int row = 0;
#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    row++;                                                                                                   \
    SET_##gpu(shape, field, key)
#include "nacre/material_keys.def"
#undef NACRE_KEY
    CHECK_MSG(nacre_material_validate(m, &err) == NACRE_OK, "%s", err.message);
    int maps[3] = {-1, -1, -1};
    nacre_params p;
    nacre_params_init(&p, m, mesh, maps, maps, maps, maps, 64);
    const nacre_layer_params *lp = &p.layers[1];
    const struct GpuLayer *g = &p.gpu[1];
#define SAME_GPU_F1(f)                                                                                 \
    CHECK_MSG(lp->f == (double)L->f && g->f == L->f, "%s: layer %.9g, params %.9g, GpuLayer %.9g", #f, \
              (double)L->f, lp->f, (double)g->f);
#define SAME_GPU_F3(f)                                                                               \
    CHECK_MSG(lp->f[0] == (double)L->f[0] && lp->f[1] == (double)L->f[1] && lp->f[2] == (double)L->f[2] && \
                  g->f.x == L->f[0] && g->f.y == L->f[1] && g->f.z == L->f[2],                       \
              "%s: layer (%g %g %g), GpuLayer (%g %g %g)", #f, L->f[0], L->f[1], L->f[2], g->f.x, g->f.y, g->f.z);
#define SAME_GPU(shape, f) SAME_GPU_##shape(f)
#define SAME_NO_GPU(shape, f)
#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    SAME_##gpu(shape, field)
#include "nacre/material_keys.def"
#undef NACRE_KEY
done:
    nacre_mesh_destroy(mesh);
    nacre_material_destroy(m);
}

/* "  key " in layer 1's summary line. */
static bool shown(const nacre_material *m, const char *key)
{
    static char buf[8192];
    nacre_material_summary(m, buf, sizeof buf);
    const char *line = strstr(buf, "\n    1 ");
    const char *end = line ? strchr(line + 1, '\n') : NULL;
    char want[64];
    snprintf(want, sizeof want, "  %s ", key);
    const char *at = line ? strstr(line, want) : NULL;
    return at && at < end;
}

static void test_summary_rows(void)
{
    nacre_material *m = nacre_material_create_default(2);
    CHECK(m != NULL);
    if (!m) return;
    int n;
    const schema_key *k = schema_group_keys(SCHEMA_LAYER, &n);
    for (int i = 0; i < n; i++) {
        if (k[i].summary == SCHEMA_S_ALWAYS || k[i].summary == SCHEMA_S_TOTAL)
            CHECK_MSG(shown(m, k[i].key), "\"%s\" (always shown) is not in the summary", k[i].key);
        if (k[i].summary == SCHEMA_S_NONE || k[i].summary == SCHEMA_S_TIMES)
            CHECK_MSG(!shown(m, k[i].key), "\"%s\" has a part of its own in the summary", k[i].key);
        if (k[i].summary != SCHEMA_S_SET || k[i].type == SCHEMA_TEXTURE) continue;
        /* A number shown when set: absent at its default, present off it. */
        CHECK_MSG(!shown(m, k[i].key), "\"%s\" at its default is in the summary", k[i].key);
        float *f = schema_field(&k[i], &m->layers[1]);
        float was = f[0];
        f[0] = inside(&k[i], i, 0, m->unit_m);
        CHECK_MSG(f[0] != was && shown(m, k[i].key), "\"%s\" set is not in the summary", k[i].key);
        f[0] = was;
    }
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_material_keys");
    NT_RUN(test_gpu_rows);
    NT_RUN(test_summary_rows);
    return nt_finish("test_material_keys");
}
