# The viewer's "save as" is the engine's material writer (nacre_material_write): files the parser
# accepts and that reproduce the material, edits included.
nacre_add_test(NAME test_view_save SOURCES test_view_save.c CPU)

# The viewer's edits onto the renderer (tools/view/apply.c and the document, no window): a
# slider reads no texture file, a texture saved on disk is read again.
nacre_add_test(NAME test_view_apply SOURCES test_view_apply.c ${PROJECT_SOURCE_DIR}/tools/view/apply.c
               ${PROJECT_SOURCE_DIR}/tools/view/document.c ${PROJECT_SOURCE_DIR}/tools/view/reload.c
               ${PROJECT_SOURCE_DIR}/tools/view/console.c)
target_link_libraries(test_view_apply PRIVATE nacre_test_render)
target_include_directories(test_view_apply PRIVATE ${PROJECT_SOURCE_DIR}/tools/view)

# The viewer's environment (tools/view/env_state.c, no window): the installed list, loads, rotation.
nacre_add_test(NAME test_view_env SOURCES test_view_env.c ${PROJECT_SOURCE_DIR}/tools/view/env_state.c CPU)
target_include_directories(test_view_env PRIVATE ${PROJECT_SOURCE_DIR}/tools/view)

# The viewer's look (tools/view/look.c, no window): the shadows checkbox over the lights, a
# scene's tone map seeding it, its screenshots tone-mapped as nacre render's PNG.
nacre_add_test(NAME test_view_look SOURCES test_view_look.c ${PROJECT_SOURCE_DIR}/tools/view/look.c CPU)
target_include_directories(test_view_look PRIVATE ${PROJECT_SOURCE_DIR}/tools/view)
# The viewer's adaptive render scale and pipeline-cache folder (tools/view/responsive.c, no window).
nacre_add_test(NAME test_view_scale SOURCES test_view_scale.c ${PROJECT_SOURCE_DIR}/tools/view/responsive.c CPU)
target_include_directories(test_view_scale PRIVATE ${PROJECT_SOURCE_DIR}/tools/view)
# The viewer's bands of rows for heavy full-resolution pictures (tools/view/bands.c, no window).
nacre_add_test(NAME test_view_bands SOURCES test_view_bands.c ${PROJECT_SOURCE_DIR}/tools/view/bands.c CPU)
target_include_directories(test_view_bands PRIVATE ${PROJECT_SOURCE_DIR}/tools/view)

# nacre view (tools/view/view.cmake builds it when GLFW and ImGui are found).
if(TARGET nacre_imgui_wrap)

  # The tone pass on the GPU without a window: against nacre_image_tonemap under every operator,
  # and its cost at 1280x800 (printed).
  nacre_add_test(NAME test_view_tone SOURCES test_view_tone.c ${PROJECT_SOURCE_DIR}/tools/view/tone_pass.c
                 ${PROJECT_SOURCE_DIR}/tools/view/swapchain.c)
  get_target_property(view_spv_dir nacre_view_spv NACRE_SPV_DIR)
  add_dependencies(test_view_tone nacre_view_spv)
  target_link_libraries(test_view_tone PRIVATE nacre_test_render)
  target_include_directories(test_view_tone PRIVATE ${PROJECT_SOURCE_DIR}/tools/view ${view_spv_dir})

  # End to end in a private Xvfb on lavapipe (skipped, exit 77, when no display can be had):
  # screenshots against nacre render, live reload and bad edits, the command line.
  add_executable(test_view_compare test_view_compare.c)
  target_link_libraries(test_view_compare PRIVATE nacre_core)
  target_compile_options(test_view_compare PRIVATE ${NACRE_WARNINGS})
  foreach(mode shot reload cli scene)
    add_test(NAME test_view_${mode}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_view.sh ${mode} $<TARGET_FILE:nacre_cli>
                     $<TARGET_FILE:test_view_compare>
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    # One X server at a time: parallel `xvfb-run -a` can race for a display number.
    # The scene case renders a scene eleven times: about 20 s here, several times that under the
    # sanitizers.
    if(mode STREQUAL "scene")
      set(view_timeout 480)
    elseif(mode STREQUAL "shot")
      # About 90 s here: each run builds a preview and then its light-map renderer on the worker.
      set(view_timeout 240)
    else()
      set(view_timeout 120)
    endif()
    set_tests_properties(test_view_${mode} PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" SKIP_RETURN_CODE 77
                         TIMEOUT ${view_timeout} RESOURCE_LOCK nacre_xvfb)
  endforeach()
endif()

# The viewer's worker thread (tools/view/builder.c, no window): the newest request wins, failures
# are handed over, cancel and stop leave nothing behind.
nacre_add_test(NAME test_view_builder SOURCES test_view_builder.c ${PROJECT_SOURCE_DIR}/tools/view/builder.c)
target_link_libraries(test_view_builder PRIVATE nacre_test_render Threads::Threads)
target_include_directories(test_view_builder PRIVATE ${PROJECT_SOURCE_DIR}/tools/view)
