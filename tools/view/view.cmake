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
  view/bands.c
  view/playback.c
  view/document.c
  view/apply.c
  view/builder.c
  view/console.c
  view/ui_setup.c
  view/window.c
  view/swapchain.c
  view/tone_pass.c
  view/camera.c
  view/reload.c
  view/pulse.c
  view/screenshot.c
  view/panel.c
  view/env_state.c
  view/env_panel.c
  view/look.c
  view/look_panel.c
  view/panel_scene.c
  view/scene_doc.c
  view/viewer_scene.c)
target_link_libraries(nacre_cli PRIVATE nacre_imgui_wrap PkgConfig::IMGUI PkgConfig::GLFW3 Vulkan::Vulkan)
target_compile_definitions(nacre_cli PRIVATE NACRE_HAVE_VIEW)
# The tone pass's SPIR-V (shaders/tonemap.comp.glsl), compiled as shaders/CMakeLists.txt compiles
# the engine's modules (a depfile for nacre/tonemap.h) but kept out of programs.def: only the
# viewer uses it, and the engine's module tables stay the engine's.
set(view_spv_dir ${CMAKE_CURRENT_BINARY_DIR}/view_spv)
file(MAKE_DIRECTORY ${view_spv_dir})
add_custom_command(
  OUTPUT ${view_spv_dir}/spv_view.h
  COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -I${PROJECT_SOURCE_DIR}/shaders
          -I${PROJECT_SOURCE_DIR}/shaders/include --vn nacre_spv_tonemap_comp --depfile ${view_spv_dir}/spv_view.h.d
          -o ${view_spv_dir}/spv_view.h ${PROJECT_SOURCE_DIR}/shaders/tonemap.comp.glsl -S comp
  DEPENDS ${PROJECT_SOURCE_DIR}/shaders/tonemap.comp.glsl
  DEPFILE ${view_spv_dir}/spv_view.h.d
  COMMENT "glslang tonemap.comp (nacre view)"
  VERBATIM)
add_custom_target(nacre_view_spv DEPENDS ${view_spv_dir}/spv_view.h)
set_target_properties(nacre_view_spv PROPERTIES NACRE_SPV_DIR ${view_spv_dir}) # for tests/view.cmake
add_dependencies(nacre_cli nacre_view_spv)
target_include_directories(nacre_cli PRIVATE ${view_spv_dir})
set_target_properties(nacre_cli PROPERTIES LINKER_LANGUAGE CXX)
