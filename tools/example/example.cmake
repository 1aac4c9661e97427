# nacre-embed (tools/example/embed.c): an application with its own Vulkan instance, device,
# swapchain, depth buffer and mesh, into whose frames nacre records its object
# (nacre_renderer_record). Headless always; the window (GLFW) when pkg-config finds glfw3.
# Its two shaders are compiled offline, like shaders/CMakeLists.txt does, into C arrays.
set(NACRE_EXAMPLE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/example)
set(NACRE_EXAMPLE_SPV ${CMAKE_CURRENT_BINARY_DIR}/example_spv)
file(MAKE_DIRECTORY ${NACRE_EXAMPLE_SPV})
set(example_spv)
foreach(stage vert frag)
  set(out ${NACRE_EXAMPLE_SPV}/embed_cube_${stage}.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 --vn embed_cube_${stage} -o ${out}
            ${NACRE_EXAMPLE_DIR}/shaders/cube.${stage}.glsl -S ${stage}
    DEPENDS ${NACRE_EXAMPLE_DIR}/shaders/cube.${stage}.glsl
    COMMENT "glslang example cube.${stage}"
    VERBATIM)
  list(APPEND example_spv ${out})
endforeach()

# The application's instance, device, queue and messenger (example/app_vulkan.c), shared with
# the test of contexts on external handles.
add_library(nacre_example_vk STATIC example/app_vulkan.c)
target_include_directories(nacre_example_vk PUBLIC ${NACRE_EXAMPLE_DIR})
target_link_libraries(nacre_example_vk PUBLIC Vulkan::Vulkan)
target_compile_options(nacre_example_vk PRIVATE ${NACRE_WARNINGS})

add_executable(nacre_embed
  example/embed.c        # options, the world, the frame loop
  example/app_image.c    # its images and buffers
  example/app_frame.c    # frames in flight, barriers around nacre's commands
  example/app_cube.c     # its own mesh and pipeline
  ${example_spv})
set_target_properties(nacre_embed PROPERTIES OUTPUT_NAME nacre-embed RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(nacre_embed PRIVATE ${NACRE_EXAMPLE_DIR} ${NACRE_EXAMPLE_SPV})
target_link_libraries(nacre_embed PRIVATE nacre_example_vk nacre Vulkan::Vulkan m)
target_compile_options(nacre_embed PRIVATE ${NACRE_WARNINGS})
target_compile_definitions(nacre_embed PRIVATE NACRE_EXAMPLE_MATERIAL="${PROJECT_SOURCE_DIR}/materials/heart.json")
if(NOT DEFINED GLFW3_FOUND)
  pkg_check_modules(GLFW3 IMPORTED_TARGET glfw3)
endif()
if(GLFW3_FOUND)
  target_sources(nacre_embed PRIVATE example/app_window.c)  # the window and its swapchain
  target_link_libraries(nacre_embed PRIVATE PkgConfig::GLFW3)
  target_compile_definitions(nacre_embed PRIVATE NACRE_EXAMPLE_WINDOW)
else()
  message(STATUS "nacre-embed: headless only (the window needs pkg-config glfw3: apt-get install libglfw3-dev)")
endif()
