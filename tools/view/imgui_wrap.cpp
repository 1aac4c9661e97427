// The viewer's only C++: Dear ImGui and its GLFW and Vulkan backends behind extern "C".
#include "imgui_wrap.h"

#include <cstdarg>

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include "nacre/util.h"

extern "C" {

bool vg_init(GLFWwindow *window, const vg_vulkan *vk)
{
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO &io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini in the user's directory
    ImGui::StyleColorsDark();
    ImGuiStyle &style = ImGui::GetStyle();
    style.WindowRounding = 4.0f;
    style.FrameRounding = 2.0f;
    if (vk->linear_target) {
        // The style is authored for UNORM targets; an _SRGB target would encode it again.
        for (ImVec4 &c : style.Colors)
            c = ImVec4(static_cast<float>(nacre_srgb_decode(c.x)), static_cast<float>(nacre_srgb_decode(c.y)),
                       static_cast<float>(nacre_srgb_decode(c.z)), c.w);
    }
    if (!ImGui_ImplGlfw_InitForVulkan(window, false)) return false;
    ImGui_ImplVulkan_InitInfo info = {};
    info.Instance = vk->instance;
    info.PhysicalDevice = vk->physical;
    info.Device = vk->device;
    info.QueueFamily = vk->queue_family;
    info.Queue = vk->queue;
    info.DescriptorPool = vk->descriptor_pool;
    info.MinImageCount = vk->min_image_count < 2 ? 2 : vk->min_image_count;
    info.ImageCount = vk->image_count < info.MinImageCount ? info.MinImageCount : vk->image_count;
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    return ImGui_ImplVulkan_Init(&info, vk->render_pass);
}

bool vg_upload_fonts(VkCommandBuffer cmd) { return ImGui_ImplVulkan_CreateFontsTexture(cmd); }
void vg_fonts_uploaded(void) { ImGui_ImplVulkan_DestroyFontUploadObjects(); }
void vg_set_min_image_count(uint32_t n) { ImGui_ImplVulkan_SetMinImageCount(n < 2 ? 2 : n); }

void vg_shutdown(void)
{
    if (!ImGui::GetCurrentContext()) return;
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

void vg_new_frame(void)
{
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
}

void vg_render(void) { ImGui::Render(); }

void vg_draw(VkCommandBuffer cmd)
{
    ImDrawData *d = ImGui::GetDrawData();
    if (d) ImGui_ImplVulkan_RenderDrawData(d, cmd);
}

bool vg_want_mouse(void) { return ImGui::GetIO().WantCaptureMouse; }
bool vg_want_keyboard(void) { return ImGui::GetIO().WantCaptureKeyboard; }
bool vg_any_active(void) { return ImGui::IsAnyItemActive(); }

void vg_glfw_mouse_button(GLFWwindow *w, int button, int action, int mods) { ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods); }
void vg_glfw_scroll(GLFWwindow *w, double dx, double dy) { ImGui_ImplGlfw_ScrollCallback(w, dx, dy); }
void vg_glfw_key(GLFWwindow *w, int key, int scancode, int action, int mods) { ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods); }
void vg_glfw_char(GLFWwindow *w, unsigned int c) { ImGui_ImplGlfw_CharCallback(w, c); }
void vg_glfw_focus(GLFWwindow *w, int focused) { ImGui_ImplGlfw_WindowFocusCallback(w, focused); }
void vg_glfw_cursor_enter(GLFWwindow *w, int entered) { ImGui_ImplGlfw_CursorEnterCallback(w, entered); }

bool vg_begin(const char *title, float x, float y, float w, float h, float alpha)
{
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(alpha);
    return ImGui::Begin(title);
}

void vg_end(void) { ImGui::End(); }

bool vg_begin_overlay(const char *id, float x, float y, float alpha)
{
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
    ImGui::SetNextWindowBgAlpha(alpha);
    return ImGui::Begin(id, nullptr,
                        ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                            ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoSavedSettings);
}

void vg_text(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ImGui::TextV(fmt, ap);
    va_end(ap);
}

void vg_text_wrapped(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ImGui::TextWrappedV(fmt, ap);
    va_end(ap);
}

void vg_text_colored(float r, float g, float b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(r, g, b, 1.0f));
    ImGui::TextWrappedV(fmt, ap);
    ImGui::PopStyleColor();
    va_end(ap);
}

void vg_text_disabled(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ImGui::TextDisabledV(fmt, ap);
    va_end(ap);
}

void vg_separator(void) { ImGui::Separator(); }
void vg_same_line(void) { ImGui::SameLine(); }
void vg_push_id(int id) { ImGui::PushID(id); }
void vg_pop_id(void) { ImGui::PopID(); }

bool vg_header(const char *label, bool default_open)
{
    return ImGui::CollapsingHeader(label, default_open ? ImGuiTreeNodeFlags_DefaultOpen : 0);
}

bool vg_tree_push(const char *label, bool default_open)
{
    return ImGui::TreeNodeEx(label, default_open ? ImGuiTreeNodeFlags_DefaultOpen : 0);
}

void vg_tree_pop(void) { ImGui::TreePop(); }

bool vg_slider_float(const char *label, float *v, float lo, float hi, const char *fmt, bool logarithmic)
{
    return ImGui::SliderFloat(label, v, lo, hi, fmt,
                              ImGuiSliderFlags_AlwaysClamp | (logarithmic ? ImGuiSliderFlags_Logarithmic : 0));
}

bool vg_slider_int(const char *label, int *v, int lo, int hi)
{
    return ImGui::SliderInt(label, v, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp);
}

bool vg_color3(const char *label, float rgb[3]) { return ImGui::ColorEdit3(label, rgb, ImGuiColorEditFlags_Float); }
bool vg_checkbox(const char *label, bool *v) { return ImGui::Checkbox(label, v); }
bool vg_combo(const char *label, int *current, const char *const *items, int count) { return ImGui::Combo(label, current, items, count); }
bool vg_button(const char *label) { return ImGui::Button(label); }
bool vg_small_button(const char *label) { return ImGui::SmallButton(label); }

bool vg_input_text(const char *label, char *buf, size_t size)
{
    return ImGui::InputText(label, buf, size, ImGuiInputTextFlags_EnterReturnsTrue);
}

bool vg_item_deactivated(void) { return ImGui::IsItemDeactivated(); }

void vg_tooltip(const char *text)
{
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

void vg_plot(const char *label, const float *values, int count, int offset, float lo, float hi, float height)
{
    ImGui::PlotLines(label, values, count, offset, nullptr, lo, hi, ImVec2(0, height));
}

void vg_set_next_item_width(float w) { ImGui::SetNextItemWidth(w); }
void vg_push_item_width(float w) { ImGui::PushItemWidth(w); }
void vg_pop_item_width(void) { ImGui::PopItemWidth(); }

}  // extern "C"
