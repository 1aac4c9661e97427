/* text_file.h - internal: paths relative to a file, and a JSON file read whole, with the checks material and scene files share:
 * regular files only (a FIFO is refused, not waited on), at most JSON_MAX_BYTES (a larger file
 * is "path:1:1: file too large", NACRE_ERROR_PARSE), read to the end rather than trusting its size.
 * Other failures are "path: cannot read: why" (NACRE_ERROR_IO). */
#ifndef NACRE_TEXT_FILE_H
#define NACRE_TEXT_FILE_H

#include <stdbool.h>
#include <stddef.h>

#include "nacre/result.h"

/* *out (malloc'd, not NUL-terminated) and its length. */
nacre_result nacre_read_text(const char *path, char **out, size_t *out_len, nacre_error *err);
/* A parser of a JSON file's text: nacre_material_parse or nacre_scene_parse behind a void *out. */
typedef nacre_result (*nacre_text_parse_fn)(const char *text, size_t len, const char *name, const char *base_dir,
                                            void *out, nacre_error *err);
/* The load-from-path both file kinds share: the file read (nacre_read_text), parsed with its
 * name in messages and its directory as the base of relative paths. On success *path_copy is a
 * malloc'd copy of path, for the loaded object's `path`; else NULL. */
nacre_result nacre_load_text(const char *path, nacre_text_parse_fn parse, void *out, char **path_copy,
                             nacre_error *err);
/* `rel` against directory base_dir (as it is when absolute or base_dir is NULL or empty);
 * malloc'd, NULL when out of memory. */
char *nacre_resolve_path(const char *base_dir, const char *rel);
/* The directory part of `path` ("dir/x.json" -> "dir", "/x" -> "/"), or NULL when it has none
 * (also when out of memory: *oom says which). */
char *nacre_dir_part(const char *path, bool *oom);

#endif
