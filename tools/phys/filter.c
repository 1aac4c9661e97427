/* The reference's pixel filter (phys.h): its names and nacre's samples per pixel at the same
 * footprint. */
#include <string.h>

#include "phys.h"

int phys_filter_aa(phys_filter f) { return f == PHYS_FILTER_POINT ? 1 : PHYS_BOX_AA; }

const char *phys_filter_name(phys_filter f) { return f == PHYS_FILTER_POINT ? "point" : "box"; }

bool phys_filter_from_name(const char *s, phys_filter *out)
{
    if (!s) return false;
    if (!strcmp(s, "box")) *out = PHYS_FILTER_BOX;
    else if (!strcmp(s, "point")) *out = PHYS_FILTER_POINT;
    else return false;
    return true;
}
