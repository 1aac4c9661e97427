/* A thin C interface to Dear ImGui 1.86 and its GLFW and Vulkan backends (imgui_wrap.cpp, the
 * viewer's only C++). Only what the panel uses; names follow ImGui's. */
#ifndef NACRE_IMGUI_WRAP_H
#define NACRE_IMGUI_WRAP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <vulkan/vulkan.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct GLFWwindow GLFWwindow;

typedef struct vg_vulkan {
    VkInstance instance;
    VkPhysicalDevice physical;
    VkDevice device;
    uint32_t queue_family;
    VkQueue queue;
    VkDescriptorPool descriptor_pool; /* needs one combined image sampler (the font) */
    VkRenderPass render_pass;
    uint32_t min_image_count, image_count;
    bool linear_target;               /* drawing into an _SRGB image: linearise the style */
} vg_vulkan;

/* Context, style, both backends. GLFW events are forwarded by the vg_glfw_* calls below. */
bool vg_init(GLFWwindow *window, const vg_vulkan *vk);
/* Records the font upload into cmd; call vg_fonts_uploaded once it has executed. */
bool vg_upload_fonts(VkCommandBuffer cmd);
void vg_fonts_uploaded(void);
void vg_set_min_image_count(uint32_t n);
void vg_shutdown(void);

void vg_new_frame(void);
void vg_render(void);                 /* ends the frame: builds the draw lists */
void vg_draw(VkCommandBuffer cmd);    /* inside the render pass */
bool vg_want_mouse(void);
bool vg_want_keyboard(void);
/* A widget is being used (a slider dragged): the viewer's adaptive render scale. */
bool vg_any_active(void);

void vg_glfw_mouse_button(GLFWwindow *w, int button, int action, int mods);
void vg_glfw_scroll(GLFWwindow *w, double dx, double dy);
void vg_glfw_key(GLFWwindow *w, int key, int scancode, int action, int mods);
void vg_glfw_char(GLFWwindow *w, unsigned int c);
void vg_glfw_focus(GLFWwindow *w, int focused);
void vg_glfw_cursor_enter(GLFWwindow *w, int entered);

/* Widgets. Those returning bool say the value changed (or the button was pressed). */
bool vg_begin(const char *title, float x, float y, float w, float h, float alpha);
void vg_end(void);
/* A borderless, input-less box (a status line); close it with vg_end. */
bool vg_begin_overlay(const char *id, float x, float y, float alpha);
void vg_text(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void vg_text_wrapped(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void vg_text_colored(float r, float g, float b, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
void vg_text_disabled(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void vg_separator(void);
void vg_same_line(void);
void vg_push_id(int id);
void vg_pop_id(void);
bool vg_header(const char *label, bool default_open);
bool vg_tree_push(const char *label, bool default_open);
void vg_tree_pop(void);
bool vg_slider_float(const char *label, float *v, float lo, float hi, const char *fmt, bool logarithmic);
bool vg_slider_int(const char *label, int *v, int lo, int hi);
bool vg_color3(const char *label, float rgb[3]);
bool vg_checkbox(const char *label, bool *v);
bool vg_combo(const char *label, int *current, const char *const *items, int count);
bool vg_button(const char *label);
bool vg_small_button(const char *label);
/* Returns true when Enter is pressed in the field. */
bool vg_input_text(const char *label, char *buf, size_t size);
bool vg_item_deactivated(void);       /* the last item stopped being edited */
void vg_tooltip(const char *text);    /* on the last item, while hovered */
void vg_plot(const char *label, const float *values, int count, int offset, float lo, float hi,
             float height);
void vg_set_next_item_width(float w);
void vg_push_item_width(float w);      /* < 0: leave -w pixels for the labels */
void vg_pop_item_width(void);

#ifdef __cplusplus
}
#endif
#endif
