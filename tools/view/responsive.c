/* The viewer's responsiveness helpers (responsive.h). */
#include "responsive.h"

#include <stdio.h>
#include <stdlib.h>

const char *view_cache_dir(const char *opt, char *buf, size_t len)
{
    const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    int n = -1;
    if (opt) n = snprintf(buf, len, "%s", opt);
    else if (xdg && *xdg) n = snprintf(buf, len, "%s/nacre", xdg);
    else if (home && *home) n = snprintf(buf, len, "%s/.cache/nacre", home);
    return n > 0 && (size_t)n < len ? buf : NULL;
}
