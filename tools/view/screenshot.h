/* `nacre view`: screenshots of the engine's image (screenshot.c). */
#ifndef NACRE_VIEW_SCREENSHOT_H
#define NACRE_VIEW_SCREENSHOT_H

#include <stddef.h>

#include "look.h"
#include "nacre/nacre.h"

/* The engine's last colour image, exactly what `nacre render` writes (a PNG through the look's
 * tone map and exposure, as nacre render --tonemap --exposure). */
nacre_result view_screenshot_engine(nacre_renderer *r, const char *path, const view_look *look, nacre_error *err);
/* "<name>-view-<n>.png" in the current directory, the first that does not exist. */
void view_screenshot_default_name(const char *name, const char *suffix, char *out, size_t len);

#endif
