# The CLI end to end: exit codes, messages, atomic output, stats.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:nacre_cli>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}")
# The look options: tone mapping, exposure, supersampling (docs/lookdev.md).
add_executable(image_pixels image_pixels.c)
target_link_libraries(image_pixels PRIVATE nacre_core)
target_compile_options(image_pixels PRIVATE ${NACRE_WARNINGS})
add_test(NAME cli_look COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_look.sh $<TARGET_FILE:nacre_cli>
         $<TARGET_FILE:image_pixels> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_look PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}")

# Nothing lost (issue 24): failed writes through the fault seam, a real full tmpfs (skipped, 77,
# where no mount namespace can be made), interrupts mid-write, dead runs' temporaries.
foreach(mode fault tmpfs interrupt caps)
  add_test(NAME cli_lost_${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_lost.sh $<TARGET_FILE:nacre_cli> ${mode}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_lost_${mode} PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" SKIP_RETURN_CODE 77)
endforeach()
# nacre render --animate: a mesh file's clip over the frames, light maps every frame, refusals.
add_test(NAME cli_anim COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_anim.sh $<TARGET_FILE:nacre_cli>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_anim PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}")
