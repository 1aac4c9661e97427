# nacre view: the interactive viewer, added to the nacre CLI when GLFW and Dear ImGui are found
# (Debian: libglfw3-dev, libimgui-dev; imgui 1.86 ships its GLFW and Vulkan backends in libimgui.a).
pkg_check_modules(GLFW3 IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
if(NOT GLFW3_FOUND OR NOT IMGUI_FOUND)
  message(STATUS "nacre view: not built (needs pkg-config glfw3 and imgui: apt-get install libglfw3-dev libimgui-dev)")
  return()
endif()

# The ImGui island: the only C++ of the viewer.
add_library(nacre_imgui_wrap STATIC view/imgui_wrap.cpp)
# nacre_core for nacre/util.h (the sRGB curve that linearises the style).
target_link_libraries(nacre_imgui_wrap PRIVATE nacre_core PkgConfig::IMGUI PkgConfig::GLFW3 Vulkan::Vulkan)
target_compile_options(nacre_imgui_wrap PRIVATE ${NACRE_WARNINGS})

target_sources(nacre_cli PRIVATE
  cli/cli_view.c
  view/viewer.c
  view/trace.c
  view/responsive.c
  view/viewer_pace.c
  view/playback.c
  view/document.c
  view/apply.c
  view/console.c
  view/ui_setup.c
  view/window.c
  view/swapchain.c
  view/camera.c
  view/reload.c
  view/pulse.c
  view/screenshot.c
  view/panel.c
  view/env_state.c
  view/env_panel.c
  view/panel_scene.c
  view/scene_doc.c
  view/viewer_scene.c)
target_link_libraries(nacre_cli PRIVATE nacre_imgui_wrap PkgConfig::IMGUI PkgConfig::GLFW3 Vulkan::Vulkan)
target_compile_definitions(nacre_cli PRIVATE NACRE_HAVE_VIEW)
set_target_properties(nacre_cli PROPERTIES LINKER_LANGUAGE CXX)
