/* `nacre view`: messages on the terminal (console.c), for every part of the viewer. */
#ifndef NACRE_VIEW_CONSOLE_H
#define NACRE_VIEW_CONSOLE_H

/* "nacre view: ..." on stdout, flushed: progress that scripts wait for (ready, reloaded, saved). */
void view_log(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* "nacre: view: ..." on stderr: a problem the viewer keeps running through. */
void view_warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

#endif
