/* `nacre view`: the document (document.c): the material being edited and what the panel and the
 * frame loop both work on: the file it came from, the display-only layer choices, the mesh, the
 * pending rebuild, save as, and the status line's text. Neither the window nor the GPU is seen
 * from here; the panel (panel.c) and the loop (viewer.c) sit above it. */
#ifndef NACRE_VIEW_DOCUMENT_H
#define NACRE_VIEW_DOCUMENT_H

#include <stdbool.h>
#include <stddef.h>

#include "nacre/nacre.h"
#include "reload.h"

#define VIEW_PATH_MAX 1024

/* Who changed what is drawn: errors name the file, or the panel's edit. */
typedef enum view_origin { VIEW_FROM_FILE = 0, VIEW_FROM_PANEL = 1 } view_origin;

/* Texture kinds of a layer, in the panel's order. */
enum { VIEW_PATH_BASE, VIEW_PATH_OPACITY, VIEW_PATH_NORMAL };

typedef struct view_doc {
    char path[VIEW_PATH_MAX];      /* the material file viewed and watched */
    char dir[VIEW_PATH_MAX];       /* its directory: texture paths resolve against it */
    nacre_material *edit;          /* the last good file, plus the panel's edits */
    nacre_material *checked;       /* the edit as it last went through the file format (its maps
                                      opened): an edit of numbers only since needs no file */
    bool dirty;                    /* panel edits not saved */
    unsigned revision;             /* bumped when the layers or their paths change other than by
                                      typing, so fields showing them refresh */
    char file_error[NACRE_ERROR_MESSAGE_MAX];
    char panel_error[NACRE_ERROR_MESSAGE_MAX];
    view_watch watch;
    unsigned reloads;

    /* Display only, never saved. */
    bool hidden[NACRE_MAX_LAYERS];
    int solo;                      /* -1: none */
    int show_lightmap;             /* -1: the colour image, else this layer's light map */

    char mesh_name[VIEW_PATH_MAX];
    nacre_mesh *mesh;
    nacre_vertex *posed;           /* the mesh's size: its vertices as the heart beat moves them */
    bool mesh_changed;             /* since the renderer was made: the next one is new (apply.c) */
    bool lightmap_size_chosen;     /* the panel picked the light-map size: kept, not fitted to the
                                      window's pixels as nacre render fits it (apply.c) */

    bool want_renderer;            /* what is drawn changed: the loop rebuilds its renderer */
    int samples;                   /* the renderer's supersampling (nacre_renderer_desc.samples) */
    view_origin want_origin;

    char save_path[VIEW_PATH_MAX];
    char message[VIEW_PATH_MAX + 128]; /* a passing message for the status line */
    double message_at;                 /* nacre_now_ms() when first shown (0: not yet) */
} view_doc;

void view_doc_init(view_doc *d, const char *path);
void view_doc_free(view_doc *d);
/* The base name of the material file. */
const char *view_doc_file_name(const view_doc *d);

/* Reads the material file; on success it replaces the edit (the file wins over panel edits).
 * `on_screen`: a renderer shows the last good material (said when the file is broken). */
bool view_doc_load(view_doc *d, bool on_screen);
/* Stats the watched files; when any changed, reloads (and says so). True when any changed. */
bool view_doc_poll(view_doc *d, bool on_screen);
/* A material dropped on the window replaces the one viewed (and watched). */
void view_doc_open(view_doc *d, const char *path, bool on_screen);
/* After a failed first load: a default material to edit until the file is fixed. */
bool view_doc_placeholder(view_doc *d);
/* "<dir>/<name>-edited.json", the panel's first save-as name. */
void view_doc_default_save_path(view_doc *d);
/* Like an editor's save as: from now on the document follows the new file. */
bool view_doc_save_as(view_doc *d, const char *path);

/* The panel changed the edit in place: rebuild from it, and it is unsaved. */
void view_doc_material_changed(view_doc *d);
/* The panel changed hide or solo: rebuild, nothing to save. */
void view_doc_display_changed(view_doc *d);
bool view_doc_layer_insert(view_doc *d, int at); /* a default layer at index `at` */
void view_doc_layer_remove(view_doc *d, int k);
/* Layer k's texture of `kind` as a text field shows it: relative to the material's directory,
 * "base.a" for an opacity from the base alpha, empty for none. */
void view_doc_path_text(const view_doc *d, int k, int kind, char *out, size_t len);
/* Applies such a text (empty: none). */
void view_doc_set_path(view_doc *d, int k, int kind, const char *typed);

/* Loads a built-in mesh or a .gltf/.glb; the old one stays when that fails. */
bool view_doc_set_mesh(view_doc *d, const char *name_or_path);

/* What is drawn: a copy of the edit with the display-only solo/hide applied. The edit is checked
 * through the file format (its maps opened) when its maps changed since the last check, else in
 * memory (nacre_material_validate): a slider edit opens no file. */
nacre_result view_doc_shown_material(view_doc *d, nacre_material **out, nacre_error *err);
/* A renderer for it failed (reported against the file or the panel's edit), or was built. */
void view_doc_build_failed(view_doc *d, const char *message, bool on_screen);
void view_doc_build_ok(view_doc *d);
/* Drawing a frame failed: said on the panel. */
void view_doc_render_failed(view_doc *d, const char *message);

/* Sets the status line's message (and stamps it when first shown). */
void view_doc_message(view_doc *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The message to show at `now_ms`, or NULL once it has been up for 6 s. */
const char *view_doc_status(view_doc *d, double now_ms);

#endif
