# Embedding (docs/embedding.md): a context on the application's own Vulkan objects, made by the
# example application's setup code (tools/example/app_vulkan.c), rendering as usual.
if(TARGET nacre_example_vk)
  nacre_add_test(NAME test_embed_context SOURCES test_embed_context.c)
  target_link_libraries(test_embed_context PRIVATE nacre_test_render nacre_example_vk)
endif()

# The example application end to end, headless (tests/test_embed.sh): a few hundred frames with
# frames in flight, validation and synchronization validation on, and the frames checked by
# test_embed_image (nacre's object beside the application's cube, depth-tested against it).
if(TARGET nacre_embed)
  # The frames' checks, run by test_embed on the frames it made (so no test of its own).
  add_executable(test_embed_image test_embed_image.c)
  target_link_libraries(test_embed_image PRIVATE nacre_testlib)
  target_compile_options(test_embed_image PRIVATE ${NACRE_WARNINGS})
  add_test(NAME test_embed COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_embed.sh
                                   $<TARGET_FILE:nacre_embed> $<TARGET_FILE:test_embed_image> 300
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_embed PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" TIMEOUT 600)
endif()
# The window and its swapchain (with GLFW), 120 frames with 3 in flight and validation on, in a
# private Xvfb (one X server at a time, as for the viewer's tests); the example exits 1 on any
# validation error.
find_program(NACRE_XVFB_RUN xvfb-run)
if(TARGET nacre_embed AND GLFW3_FOUND AND NACRE_XVFB_RUN)
  add_test(NAME test_embed_window
           COMMAND ${NACRE_XVFB_RUN} -a -s "-screen 0 640x480x24 -nolisten tcp" $<TARGET_FILE:nacre_embed> --validate
                   --size 160x120 --frames 120 --frames-in-flight 3
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_embed_window PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" TIMEOUT 300 RESOURCE_LOCK nacre_xvfb)
endif()
