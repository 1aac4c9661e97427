/* The GLFW window: no client API (Vulkan draws), and input collected for the frame loop. Events
 * go to the ImGui wrapper first; what the panel does not want drives the camera. */
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "imgui_wrap.h"
#include "window.h"

static view_input *input_of(GLFWwindow *w) { return glfwGetWindowUserPointer(w); }

static int button_slot(int button)
{
    switch (button) {
    case GLFW_MOUSE_BUTTON_LEFT: return 0;
    case GLFW_MOUSE_BUTTON_RIGHT: return 1;
    case GLFW_MOUSE_BUTTON_MIDDLE: return 2;
    default: return -1;
    }
}

static void on_mouse_button(GLFWwindow *w, int button, int action, int mods)
{
    view_input *in = input_of(w);
    if (in->ui_ready) vg_glfw_mouse_button(w, button, action, mods);
    in->events = true;
    int b = button_slot(button);
    if (b < 0) return;
    if (action == GLFW_PRESS) {
        /* A press on the panel belongs to the panel for the whole drag. */
        if (in->ui_ready && vg_want_mouse()) return;
        in->down[b] = true;
        in->press_mods[b] = mods;
        if (b == 0) in->press_x = in->last_x, in->press_y = in->last_y, in->moved = 0;
    } else if (action == GLFW_RELEASE) {
        /* A click picks (a scene's object); a drag orbits. */
        if (b == 0 && in->down[0] && in->moved < 4.0)
            in->clicked = true, in->click_x = in->press_x, in->click_y = in->press_y;
        in->down[b] = false;
    }
}

static void on_cursor(GLFWwindow *w, double x, double y)
{
    view_input *in = input_of(w);
    in->events = true;
    if (in->have_last)
        for (int b = 0; b < 3; ++b)
            if (in->down[b]) in->drag_dx[b] += x - in->last_x, in->drag_dy[b] += y - in->last_y;
    if (in->have_last && in->down[0]) in->moved += fabs(x - in->last_x) + fabs(y - in->last_y);
    in->last_x = x, in->last_y = y;
    in->have_last = true;
}

static void on_scroll(GLFWwindow *w, double dx, double dy)
{
    view_input *in = input_of(w);
    if (in->ui_ready) vg_glfw_scroll(w, dx, dy);
    in->events = true;
    if (!(in->ui_ready && vg_want_mouse())) in->scroll += dy;
}

static void on_key(GLFWwindow *w, int key, int scancode, int action, int mods)
{
    view_input *in = input_of(w);
    if (in->ui_ready) vg_glfw_key(w, key, scancode, action, mods);
    in->events = true;
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    if (in->ui_ready && vg_want_keyboard()) return;
    if (in->key_count < VIEW_MAX_KEYS) in->keys[in->key_count++] = (view_key){key, mods};
}

static void on_char(GLFWwindow *w, unsigned int c)
{
    view_input *in = input_of(w);
    if (in->ui_ready) vg_glfw_char(w, c);
    in->events = true;
}

static void on_focus(GLFWwindow *w, int focused)
{
    view_input *in = input_of(w);
    if (in->ui_ready) vg_glfw_focus(w, focused);
    in->events = true;
    if (!focused) memset(in->down, 0, sizeof in->down);
}

static void on_enter(GLFWwindow *w, int entered)
{
    view_input *in = input_of(w);
    if (in->ui_ready) vg_glfw_cursor_enter(w, entered);
    in->events = true;
    in->have_last = false;
}

static void on_drop(GLFWwindow *w, int count, const char **paths)
{
    view_input *in = input_of(w);
    in->events = true;
    if (count < 1) return;
    free(in->dropped);
    in->dropped = strdup(paths[count - 1]);
}

static void on_damage(GLFWwindow *w) { input_of(w)->events = true; }
static void on_size(GLFWwindow *w, int width, int height)
{
    (void)width, (void)height;
    input_of(w)->events = true;
}

static void on_glfw_error(int code, const char *msg)
{
    /* Only reported through glfwInit/glfwCreateWindow failing; kept for the message. */
    (void)code, (void)msg;
}

GLFWwindow *view_window_create(int width, int height, const char *title, view_input *in, nacre_error *err)
{
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) {
        const char *why = NULL;
        glfwGetError(&why);
        snprintf(err->message, sizeof err->message,
                 "cannot open a window: %s (no display? set DISPLAY, or run under xvfb-run)", why ? why : "glfwInit failed");
        err->code = NACRE_ERROR_UNSUPPORTED;
        return NULL;
    }
    if (!glfwVulkanSupported()) {
        snprintf(err->message, sizeof err->message, "cannot open a window: GLFW found no Vulkan loader");
        err->code = NACRE_ERROR_UNSUPPORTED;
        glfwTerminate();
        return NULL;
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    GLFWwindow *w = glfwCreateWindow(width, height, title, NULL, NULL);
    if (!w) {
        const char *why = NULL;
        glfwGetError(&why);
        snprintf(err->message, sizeof err->message, "cannot open a window: %s", why ? why : "glfwCreateWindow failed");
        err->code = NACRE_ERROR_UNSUPPORTED;
        glfwTerminate();
        return NULL;
    }
    memset(in, 0, sizeof *in);
    glfwSetWindowUserPointer(w, in);
    glfwSetMouseButtonCallback(w, on_mouse_button);
    glfwSetCursorPosCallback(w, on_cursor);
    glfwSetScrollCallback(w, on_scroll);
    glfwSetKeyCallback(w, on_key);
    glfwSetCharCallback(w, on_char);
    glfwSetWindowFocusCallback(w, on_focus);
    glfwSetCursorEnterCallback(w, on_enter);
    glfwSetDropCallback(w, on_drop);
    glfwSetWindowRefreshCallback(w, on_damage);
    glfwSetFramebufferSizeCallback(w, on_size);
    return w;
}

void view_window_destroy(GLFWwindow *w)
{
    if (w) {
        view_input *in = input_of(w);
        if (in) free(in->dropped), in->dropped = NULL;
        glfwDestroyWindow(w);
    }
    glfwTerminate();
}

VkResult view_window_create_surface(void *user, VkInstance instance, VkSurfaceKHR *out)
{
    return glfwCreateWindowSurface(instance, (GLFWwindow *)user, NULL, out);
}

const char *const *view_window_instance_extensions(uint32_t *count)
{
    return glfwGetRequiredInstanceExtensions(count);
}

void view_input_take(view_input *in)
{
    memset(in->drag_dx, 0, sizeof in->drag_dx);
    memset(in->drag_dy, 0, sizeof in->drag_dy);
    in->scroll = 0;
    in->key_count = 0;
    in->clicked = false;
    in->events = false;
}
