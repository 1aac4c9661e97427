/* Progress lines on stderr for work past two seconds (nacre render, nacre check). */
#ifndef NACRE_CLI_PROGRESS_H
#define NACRE_CLI_PROGRESS_H

#include <stdbool.h>

/* Starts the clock for `cmd`. Lines are printed only when stderr is a terminal or `force`
 * (--progress), and only once the command has run NACRE_PROGRESS_AFTER_S seconds (default 2):
 * quick work stays silent. */
void cli_progress_start(const char *cmd, bool force);
/* The stage now in hand ("loading mesh.glb"): printed as it begins once past the threshold,
 * and again every two seconds while it lasts (a watcher thread: one blocking call, such as a
 * glTF's atlas or 2048^2 light maps, is reported while it runs). */
void cli_progress_stage(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* Stops the watcher; "done (N s)" when any line was printed. */
void cli_progress_stop(void);

#endif
