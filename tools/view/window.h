/* `nacre view`: the GLFW window and the input it collects for the frame loop (window.c). */
#ifndef NACRE_VIEW_WINDOW_H
#define NACRE_VIEW_WINDOW_H

#include <stdbool.h>
#include <stdint.h>

#include "nacre/nacre.h"
#include "nacre/vulkan.h"

typedef struct GLFWwindow GLFWwindow;

#define VIEW_MAX_KEYS 32

typedef struct view_key {
    int key, mods;
} view_key;

typedef struct view_input {
    double drag_dx[3], drag_dy[3]; /* cursor motion per held button, since last taken */
    bool down[3];                  /* button held, pressed outside the panel */
    double press_x, press_y, moved; /* left button: where it went down, how far it went since */
    bool clicked;                  /* left press and release outside the panel without a drag */
    double click_x, click_y;       /* window coordinates of the click */
    int press_mods[3];             /* modifiers when it was pressed */
    double last_x, last_y;
    bool have_last;
    double scroll;
    view_key keys[VIEW_MAX_KEYS];
    int key_count;
    char *dropped;                 /* last file dropped on the window (malloc'd) */
    bool events;                   /* anything happened since last taken */
    bool ui_ready;                 /* forward events to the ImGui wrapper */
} view_input;

/* Creates the GLFW window (no client API); fills err->message on failure. */
GLFWwindow *view_window_create(int width, int height, const char *title, view_input *in, nacre_error *err);
void view_window_destroy(GLFWwindow *w);
/* nacre_vulkan_interop.create_surface: `user` is the GLFWwindow. */
VkResult view_window_create_surface(void *user, VkInstance instance, VkSurfaceKHR *out);
/* GLFW's required instance extensions. */
const char *const *view_window_instance_extensions(uint32_t *count);
void view_input_take(view_input *in);  /* clears the per-frame deltas, keys and events */

#endif
