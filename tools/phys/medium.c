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

bool phys_medium_parse(const char *s, phys_medium *out)
{
    phys_medium m = {{0, 0, 0}, {0, 0, 0}, 0};
    if (!s) return false;
    const char *c1 = strchr(s, ','), *c2 = c1 ? strchr(c1 + 1, ',') : NULL;
    if (!c1 || !channels(s, (size_t)(c1 - s), m.scatter)) return false;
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

bool phys_medium_on(const phys_medium *m)
{
    for (int c = 0; c < 3; ++c)
        if (m->scatter[c] > 0 || m->absorb[c] > 0) return true;
    return false;
}

static int put(char *buf, size_t len, const float v[3])
{
    if (v[0] == v[1] && v[1] == v[2]) return snprintf(buf, len, "%g", v[0]);
    return snprintf(buf, len, "%g/%g/%g", v[0], v[1], v[2]);
}

void phys_medium_text(const phys_medium *m, char *buf, size_t len)
{
    size_t o = (size_t)put(buf, len, m->scatter);
    if (o < len) o += (size_t)snprintf(buf + o, len - o, ",");
    if (o < len) o += (size_t)put(buf + o, len - o, m->absorb);
    if (o < len) snprintf(buf + o, len - o, ",%g", m->g);
}
