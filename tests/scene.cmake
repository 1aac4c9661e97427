# Scenes on the CPU: scene files, glTF materials, textures, lights and camera, picking, hostile
# files (tests/test_scene.c); every glTF of ../shared/assets with --assets (skipped when absent);
# `nacre check SCENE` end to end (tests/test_cli_scene.sh); light-map sizes and progress
# (tests/test_cli_cost.sh).
nacre_add_test(NAME test_scene SOURCES test_scene.c CPU)
nacre_add_test(NAME test_scene_assets SOURCES test_scene.c CPU ARGS --assets)
# Light-map texels per pixel in the default view, and the sizes that follow it (issue 21 point 2).
nacre_add_test(NAME test_texel_density SOURCES test_texel_density.c CPU)
if(TARGET nacre_cli)
  add_test(NAME cli_scene COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_scene.sh $<TARGET_FILE:nacre_cli>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_scene PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}")
  # Light-map sizes from texel density and the picture's budget, and progress, end to end.
  add_test(NAME cli_cost COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_cost.sh $<TARGET_FILE:nacre_cli>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_cost PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}")
endif()
