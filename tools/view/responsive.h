/* `nacre view`: what keeps the viewer answering (issue 21 point 3, docs/performance.md): the
 * pipeline cache's folder, and the render scale chosen from the last frames' times while the
 * user drags. Pure functions: tests/test_view_scale.c checks them without a window. */
#ifndef NACRE_VIEW_RESPONSIVE_H
#define NACRE_VIEW_RESPONSIVE_H

#include <stdbool.h>
#include <stddef.h>

/* The pipeline cache's folder into buf: `opt` (--pipeline-cache), else $XDG_CACHE_HOME/nacre,
 * else $HOME/.cache/nacre. NULL (no cache file) for "" or without either variable. */
const char *view_cache_dir(const char *opt, char *buf, size_t len);

#endif
