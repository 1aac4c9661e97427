/* `nacre view`: material files (material_write.c), the one part of the viewer that tests link
 * alone. The rest of the viewer has a header per file (viewer.h, document.h, panel.h, ...). */
#ifndef NACRE_VIEW_H
#define NACRE_VIEW_H

#include "nacre/nacre.h"

/* The material as a file in the format of docs/materials.md. Texture paths are written relative
 * to `dir` when they can be (else absolute). Returns a malloc'd string, NULL on out of memory. */
char *view_material_to_json(const nacre_material *m, const char *dir, const char *comment);
/* Writes it to `path` atomically (temp file in the same directory, then rename), after checking
 * that the parser accepts the text (else nothing is written and err says why). */
nacre_result view_material_save(const nacre_material *m, const char *path, nacre_error *err);
/* A deep copy, through the same JSON and the engine's own parser, so it is validated exactly as a
 * file would be; `dir` resolves its texture paths. Errors name `name`. */
nacre_result view_material_copy(const nacre_material *m, const char *dir, const char *name,
                                nacre_material **out, nacre_error *err);
/* The directory of `path` ("." when it has none); malloc'd. */
char *view_dirname(const char *path);
/* `path` relative to directory `dir` if both resolve and share more than the root, else `path`
 * made absolute, else `path` as given. */
char *view_relative_path(const char *path, const char *dir);

#endif
