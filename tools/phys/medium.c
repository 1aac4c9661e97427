/* The medium between the sheets (phys.h): its command-line form and its text. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "phys.h"

/* "X" or "R/G/B", each >= 0 and finite, into v[3]; false on anything else. */
static bool channels(const char *s, size_t n, float v[3])
{
    char buf[96];
    if (n == 0 || n >= sizeof buf) return false;
    memcpy(buf, s, n), buf[n] = '\0';
    char *p = buf;
    int k = 0;
    for (; k < 3; ++k) {
        char *end;
        double x = strtod(p, &end);
        if (end == p || !(x >= 0) || x > 1e6) return false;
        v[k] = (float)x;
        if (*end == '\0') break;
        if (*end != '/') return false;
        p = end + 1;
    }
    if (k == 0) v[1] = v[2] = v[0];
    else if (k != 2) return false;
    return true;
}

/* One medium "S,A[,G][@T]" of n characters; `last` when it must not have a thickness. */
static bool slab(const char *s, size_t n, bool last, phys_slab *out)
{
    char buf[320];
    if (n == 0 || n >= sizeof buf) return false;
    memcpy(buf, s, n), buf[n] = '\0';
    phys_slab m = {{0, 0, 0}, {0, 0, 0}, 0, 0};
    char *at = strchr(buf, '@');
    if (at) {
        char *end;
        double t = strtod(at + 1, &end);
        /* Every medium but the last has a thickness; the last reaches the deepest sheet. */
        if (last || end == at + 1 || *end != '\0' || !(t > 0) || t > 1e6) return false;
        m.thickness_mm = (float)t;
        *at = '\0';
    } else if (!last) {
        return false;
    }
    const char *c1 = strchr(buf, ','), *c2 = c1 ? strchr(c1 + 1, ',') : NULL;
    if (!c1 || !channels(buf, (size_t)(c1 - buf), m.scatter)) return false;
    size_t an = c2 ? (size_t)(c2 - c1 - 1) : strlen(c1 + 1);
    if (!channels(c1 + 1, an, m.absorb)) return false;
    if (c2) {
        char *end;
        double g = strtod(c2 + 1, &end);
        if (end == c2 + 1 || *end != '\0' || !(g > -1 && g < 1)) return false;
        m.g = (float)g;
    }
    *out = m;
    return true;
}

bool phys_medium_parse(const char *s, phys_medium *out)
{
    if (!s) return false;
    phys_medium m;
    memset(&m, 0, sizeof m);
    for (const char *p = s;;) {
        const char *end = strchr(p, ';');
        if (m.count == PHYS_MEDIA_MAX) return false;
        if (!slab(p, end ? (size_t)(end - p) : strlen(p), end == NULL, &m.slab[m.count])) return false;
        ++m.count;
        if (!end) break;
        p = end + 1;
    }
    *out = m;
    return true;
}

bool phys_medium_on(const phys_medium *m)
{
    for (int i = 0; i < m->count; ++i)
        for (int c = 0; c < 3; ++c)
            if (m->slab[i].scatter[c] > 0 || m->slab[i].absorb[c] > 0) return true;
    return false;
}

static int put(char *buf, size_t len, const float v[3])
{
    if (v[0] == v[1] && v[1] == v[2]) return snprintf(buf, len, "%g", v[0]);
    return snprintf(buf, len, "%g/%g/%g", v[0], v[1], v[2]);
}

void phys_medium_text(const phys_medium *m, char *buf, size_t len)
{
    /* Room for PHYS_MEDIA_MAX media of seven %g numbers each. */
    char t[PHYS_MEDIA_MAX * 120 + 8];
    int o = 0;
    for (int i = 0; i < m->count; ++i) {
        const phys_slab *l = &m->slab[i];
        if (i) t[o++] = ';';
        o += put(t + o, sizeof t - (size_t)o, l->scatter);
        t[o++] = ',';
        o += put(t + o, sizeof t - (size_t)o, l->absorb);
        o += snprintf(t + o, sizeof t - (size_t)o, ",%g", l->g);
        if (l->thickness_mm > 0) o += snprintf(t + o, sizeof t - (size_t)o, "@%g", l->thickness_mm);
    }
    snprintf(buf, len, "%s", m->count ? t : "0,0,0");
}
