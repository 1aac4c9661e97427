/* docs/materials.md against the key table (engine/material/material_schema.h): its key tables (the
 * top-level keys, the specular keys, the layer keys) list exactly the table's keys, in its order,
 * each row's type, default, allowed range and meaning as the table gives them; its units table
 * lists exactly the table's units; its example of a validation message is the validator's. Both
 * ways: a key added to the table without documenting it fails, and so does a documented key the
 * table lacks. */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "material_schema.h"
#include "testlib.h"

#define MAX_ROWS 32
#define CELL 512

typedef struct row {
    char cell[5][CELL];
    int cells;
} row;

typedef struct doc_table {
    row rows[MAX_ROWS];
    int count;
} doc_table;

static char doc[65536];

/* "| a | b |" -> cells, trimmed. */
static void split_row(const char *line, size_t n, row *r)
{
    r->cells = 0;
    const char *p = line + 1, *end = line + n;
    while (p < end && r->cells < 5) {
        const char *bar = memchr(p, '|', (size_t)(end - p));
        if (!bar) break;
        const char *a = p, *b = bar;
        while (a < b && *a == ' ') a++;
        while (b > a && b[-1] == ' ') b--;
        snprintf(r->cell[r->cells++], CELL, "%.*s", (int)(b - a), a);
        p = bar + 1;
    }
}

/* The `which`-th table (0-based) after the heading line `heading`, header and rule left out. */
static bool find_table(const char *heading, int which, doc_table *t)
{
    t->count = 0;
    const char *h = strstr(doc, heading);
    if (!h) return false;
    const char *next_heading = strstr(h + strlen(heading), "\n## ");
    const char *p = h;
    for (int seen = -1; (p = strstr(p, "\n|")) && (!next_heading || p < next_heading);) {
        if (++seen < which) { /* skip this table */
            while (p && p[1] == '|') p = strchr(p + 1, '\n');
            if (!p) return false;
            continue;
        }
        p++;
        for (int line = 0; *p == '|'; line++) {
            const char *eol = strchr(p, '\n');
            size_t n = eol ? (size_t)(eol - p) : strlen(p);
            if (line >= 2 && t->count < MAX_ROWS) split_row(p, n, &t->rows[t->count++]);
            p += n + (eol ? 1 : 0);
        }
        return true;
    }
    return false;
}

/* ---- what the docs' columns say for a key, from its row of the table */

static const char *type_text(const schema_key *k)
{
    switch (k->type) {
    case SCHEMA_VERSION:
    case SCHEMA_INT: return "integer";
    case SCHEMA_NUMBER: return k->unit == SCHEMA_LENGTH ? "number (length)" : "number";
    case SCHEMA_SCALE: return "number";
    case SCHEMA_STRING:
    case SCHEMA_ENUM:
    case SCHEMA_UNITS: return "string";
    case SCHEMA_BOOL: return "`true` / `false`";
    case SCHEMA_GREY_RGB: return "number or `[r, g, b]`";
    case SCHEMA_RGB: return "`[r, g, b]`";
    case SCHEMA_COLOUR_MAP: return "texture path or `[r, g, b]`";
    case SCHEMA_OPACITY: return "number, texture path, or `\"base.a\"`";
    case SCHEMA_TEXTURE: return "texture path";
    case SCHEMA_OBJECT: return "number or object";
    case SCHEMA_LAYERS: return "array of layer objects";
    }
    return "?";
}

static void names_text(const schema_key *k, char *buf, size_t n)
{
    size_t o = 0;
    buf[0] = '\0';
    for (int i = 0; i < k->name_count && o < n; i++)
        o += (size_t)snprintf(buf + o, n - o, "%s`\"%s\"`", i ? ", " : "", k->names[i]);
}

static void default_text(const schema_key *k, char *buf, size_t n)
{
    const double *d = k->def;
    if (k->flags & SCHEMA_REQUIRED) {
        snprintf(buf, n, "**required**");
    } else if (k->default_doc) {
        snprintf(buf, n, "%s", k->default_doc);
    } else if (k->type == SCHEMA_ENUM || k->type == SCHEMA_UNITS) {
        snprintf(buf, n, "`\"%s\"`", k->names[(int)d[0]]);
    } else if (k->type == SCHEMA_BOOL) {
        snprintf(buf, n, "`%s`", d[0] ? "true" : "false");
    } else if ((k->type == SCHEMA_GREY_RGB && d[0] == d[1] && d[1] == d[2]) || k->type == SCHEMA_NUMBER ||
               k->type == SCHEMA_INT || k->type == SCHEMA_OPACITY ||
               k->type == SCHEMA_SCALE) {
        snprintf(buf, n, "`%.10g`", d[0]);
    } else if (k->type == SCHEMA_GREY_RGB || k->type == SCHEMA_RGB || k->type == SCHEMA_COLOUR_MAP) {
        snprintf(buf, n, "`[%.10g, %.10g, %.10g]`", d[0], d[1], d[2]);
    } else if (k->type == SCHEMA_OBJECT) { /* its keys' defaults: "strength 0, power 64" */
        int count;
        const schema_key *s = schema_group_keys(SCHEMA_SPECULAR, &count);
        size_t o = 0;
        buf[0] = '\0';
        for (int i = 0; i < count && o < n; i++) {
            if (s[i].type == SCHEMA_TEXTURE) continue; /* none: a map is only there when given */
            if (s[i].type == SCHEMA_ENUM)
                o += (size_t)snprintf(buf + o, n - o, "%s%s `\"%s\"`", i ? ", " : "", s[i].key, s[i].names[(int)s[i].def[0]]);
            else
                o += (size_t)snprintf(buf + o, n - o, "%s%s %.10g", i ? ", " : "", s[i].key, s[i].def[0]);
        }
    } else {
        snprintf(buf, n, "?");
    }
}

/* The unit after a range, with `sep` before it: " units", ", sRGB", ", linear". */
static const char *unit_text(schema_unit u, const char *sep)
{
    static char buf[32];
    static const char *const names[] = {"", "units", "1/units", "sRGB", "linear"};
    snprintf(buf, sizeof buf, "%s%s", u == SCHEMA_PLAIN ? "" : sep, names[u]);
    return buf;
}

static void allowed_text(const schema_key *k, char *buf, size_t n)
{
    char list[256];
    switch (k->type) {
    case SCHEMA_VERSION: snprintf(buf, n, k->hi > k->lo ? "`%.10g` to `%.10g`" : "`%.10g`", k->lo, k->hi); break;
    case SCHEMA_STRING: snprintf(buf, n, "any"); break;
    case SCHEMA_ENUM:
    case SCHEMA_UNITS: names_text(k, buf, n); break;
    case SCHEMA_INT:
        if (k->ints) {
            schema_choices(k, "", buf, n);
        } else {
            snprintf(list, sizeof list, "%sin [%.10g, %.10g]", k->flags & SCHEMA_POW2 ? "a power of two " : "", k->lo,
                     k->hi);
            if (k->flags & SCHEMA_API_WIDER)
                snprintf(buf, n, "%s; through the API %.10g to the device's limit", list, k->api_lo);
            else
                snprintf(buf, n, "%s", list);
        }
        break;
    case SCHEMA_NUMBER:
    case SCHEMA_SCALE:
        snprintf(buf, n, "%s[%.10g, %.10g]%s%s", k->flags & SCHEMA_OR_ZERO ? "0 (off), or " : "", k->lo, k->hi,
                 unit_text(k->unit, " "),
                 k->flags & SCHEMA_ZERO_ON_LAYER0 ? "; must be 0 on layer 0" : "");
        break;
    case SCHEMA_GREY_RGB: snprintf(buf, n, "each in [%.10g, %.10g]%s", k->lo, k->hi, unit_text(k->unit, ", ")); break;
    case SCHEMA_RGB:
    case SCHEMA_COLOUR_MAP:
        snprintf(buf, n, "components in [%.10g, %.10g]%s", k->lo, k->hi, unit_text(k->unit, ", "));
        break;
    case SCHEMA_OPACITY: snprintf(buf, n, "number in [%.10g, %.10g]", k->lo, k->hi); break;
    case SCHEMA_BOOL:
        if (k->needs) snprintf(buf, n, "`true` needs `%s`", k->needs);
        else snprintf(buf, n, "%s", "");
        break;
    case SCHEMA_TEXTURE: snprintf(buf, n, "%s", ""); break;
    case SCHEMA_OBJECT: snprintf(buf, n, "see below"); break;
    case SCHEMA_LAYERS: snprintf(buf, n, "%.10g to %.10g elements", k->lo, k->hi); break;
    }
}

/* ---- the comparison */

static const row *doc_row(const doc_table *t, const char *key)
{
    char quoted[80];
    snprintf(quoted, sizeof quoted, "`%s`", key);
    for (int i = 0; i < t->count; i++)
        if (!strcmp(t->rows[i].cell[0], quoted)) return &t->rows[i];
    return NULL;
}

static void compare(const char *what, const char *heading, int which, schema_group g)
{
    doc_table t;
    CHECK_MSG(find_table(heading, which, &t) && t.count > 0, "%s: no table under \"%s\"", what, heading);
    int count;
    const schema_key *k = schema_group_keys(g, &count);
    /* Documented keys the table lacks. */
    for (int i = 0; i < t.count; i++) {
        const char *c = t.rows[i].cell[0];
        size_t n = strlen(c);
        char key[80] = "";
        if (n > 2 && c[0] == '`' && c[n - 1] == '`') snprintf(key, sizeof key, "%.*s", (int)n - 2, c + 1);
        CHECK_MSG(schema_find(g, key), "%s: docs/materials.md documents %s, which the key table lacks", what, c);
    }
    /* Keys of the table the docs lack or describe otherwise, and the order. */
    CHECK_MSG(t.count == count, "%s: %d keys documented, %d in the table", what, t.count, count);
    for (int i = 0; i < count; i++) {
        const row *r = doc_row(&t, k[i].key);
        CHECK_MSG(r, "%s: \"%s\" is in the key table but not in docs/materials.md", what, k[i].key);
        if (!r) continue;
        CHECK_MSG(i < t.count && r == &t.rows[i], "%s: \"%s\" is row %d of the docs, key %d of the table", what,
                  k[i].key, (int)(r - t.rows), i);
        CHECK_MSG(r->cells == 5, "%s: \"%s\": %d columns, want key | type | default | allowed | meaning", what,
                  k[i].key, r->cells);
        char want[4][CELL];
        snprintf(want[0], CELL, "%s", type_text(&k[i]));
        default_text(&k[i], want[1], CELL);
        allowed_text(&k[i], want[2], CELL);
        snprintf(want[3], CELL, "%s", k[i].doc ? k[i].doc : "");
        static const char *const column[] = {"type", "default", "allowed", "meaning"};
        for (int c = 0; c < 4 && c + 1 < r->cells; c++)
            CHECK_MSG(!strcmp(r->cell[c + 1], want[c]), "%s: \"%s\" %s:\n   docs  \"%s\"\n  table  \"%s\"", what,
                      k[i].key, column[c], r->cell[c + 1], want[c]);
    }
}

/* | `"mm"` | 0.001 m (the default) |: the names, their metres and the default. */
static void compare_units(void)
{
    doc_table t;
    CHECK_MSG(find_table("\n## Units\n", 0, &t), "no units table");
    const schema_key *k = schema_find(SCHEMA_TOP, "units");
    CHECK_MSG(t.count == k->name_count, "%d units documented, %d in the table", t.count, k->name_count);
    for (int i = 0; i < t.count && i < k->name_count; i++) {
        char want[64];
        snprintf(want, sizeof want, "`\"%s\"`", k->names[i]);
        const row *r = &t.rows[i];
        CHECK_MSG(!strcmp(r->cell[0], want), "units row %d: \"%s\", want %s", i, r->cell[0], want);
        char *end = NULL;
        double metres = strtod(r->cell[1], &end);
        CHECK_MSG(metres == k->metres[i] && end && !strncmp(end, " m", 2), "units %s: \"%s\", want %.10g m", want,
                  r->cell[1], k->metres[i]);
        bool is_default = strstr(r->cell[1], "(the default)") != NULL;
        CHECK_MSG(is_default == (i == (int)k->def[0]), "units %s: \"(the default)\" %s", want,
                  is_default ? "on the wrong row" : "missing");
    }
}

/* The example message of "Materials built in memory" is what the validator says for it. */
static void compare_api_example(void)
{
    const char *ex = strstr(doc, "\n```\nmaterial: ");
    CHECK_MSG(ex, "no validation example in docs/materials.md");
    if (!ex) return;
    ex += 5;
    char want[256];
    snprintf(want, sizeof want, "%.*s", (int)strcspn(ex, "\n"), ex);
    nacre_material *m = nacre_material_create_default(2);
    if (!m) return;
    m->layers[1].depth_m = 2000.0f;
    nacre_error err = {0};
    CHECK(nacre_material_validate(m, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_MSG(!strcmp(err.message, want), "\n   docs  \"%s\"\n  validator  \"%s\"", want, err.message);
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_material_docs");
    FILE *f = fopen(nt_src("docs/materials.md"), "rb");
    CHECK(f != NULL);
    if (!f) return nt_finish("test_material_docs");
    size_t n = fread(doc, 1, sizeof doc - 1, f);
    fclose(f);
    doc[n] = '\0';
    CHECK(n < sizeof doc - 1);
    NT_CASE("top_keys", compare("top-level keys", "\n## Top-level keys\n", 0, SCHEMA_TOP));
    NT_CASE("specular_keys", compare("specular keys", "\n## Top-level keys\n", 1, SCHEMA_SPECULAR));
    NT_CASE("layer_keys", compare("layer keys", "\n## Layer keys\n", 0, SCHEMA_LAYER));
    NT_RUN(compare_units);
    NT_RUN(compare_api_example);
    return nt_finish("test_material_docs");
}
