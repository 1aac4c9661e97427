# nacre-embed (tools/example/embed.c): an application with its own Vulkan instance, device,
# swapchain, depth buffer and mesh, into whose frames nacre records its object
# (nacre_renderer_record). Headless always; the window (GLFW) when pkg-config finds glfw3.
# Its two shaders are compiled offline, like shaders/CMakeLists.txt does, into C arrays.
set(NACRE_EXAMPLE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/example)
# The application's instance, device, queue and messenger (example/app_vulkan.c), shared with
# the test of contexts on external handles.
add_library(nacre_example_vk STATIC example/app_vulkan.c)
target_include_directories(nacre_example_vk PUBLIC ${NACRE_EXAMPLE_DIR})
target_link_libraries(nacre_example_vk PUBLIC Vulkan::Vulkan)
target_compile_options(nacre_example_vk PRIVATE ${NACRE_WARNINGS})

