# ctest suite. Vulkan tests run on lavapipe with the Khronos validation layer and
# synchronization validation on (NACRE_VALIDATE=1); any validation error fails the test.
set(NACRE_LVP_ICD /usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
set(NACRE_TEST_ENV
  "VK_DRIVER_FILES=${NACRE_LVP_ICD}"
  "NACRE_VALIDATE=1"
  "NACRE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "NACRE_BINARY_DIR=${PROJECT_BINARY_DIR}"
  "NACRE_SHARED_ASSETS=${PROJECT_SOURCE_DIR}/../shared/assets")
if(NACRE_SANITIZE)
  # lavapipe itself leaks a little; CPU-only tests keep leak checking (see nacre_add_cpu_test).
  list(APPEND NACRE_TEST_ENV "ASAN_OPTIONS=detect_leaks=0")
else()
  # The stored references must match the code (tests/support/ref_store.h): a missing one fails.
  # Under the sanitizers a missing one is computed instead, as the Debug build's floating point
  # need not give the optimized build's keys.
  list(APPEND NACRE_TEST_ENV "NACRE_REF_DATA=require")
endif()

# The tests' shared helpers (tests/support): CHECKs, the tally and named cases for every test;
# one context, rendering and generated textures for the GPU tests; the stability tests' frames.
add_library(nacre_testlib STATIC support/testlib.c support/cli_run.c)
target_link_libraries(nacre_testlib PUBLIC nacre_core m)
target_include_directories(nacre_testlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_options(nacre_testlib PRIVATE ${NACRE_WARNINGS})
add_library(nacre_test_render STATIC support/render_util.c)
target_link_libraries(nacre_test_render PUBLIC nacre_testlib nacre)
target_compile_options(nacre_test_render PRIVATE ${NACRE_WARNINGS})
add_library(nacre_test_stability STATIC support/test_stability_util.c)
target_link_libraries(nacre_test_stability PUBLIC nacre_test_render)
target_compile_options(nacre_test_stability PRIVATE ${NACRE_WARNINGS})

# nacre_add_test(NAME name SOURCES a.c ... [CPU] [ARGS ...])
# CPU tests link only nacre_core (no Vulkan) and keep leak checking under the sanitizers.
function(nacre_add_test)
  cmake_parse_arguments(T "CPU" "NAME" "SOURCES;ARGS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE nacre_testlib)
  if(NOT T_CPU)
    target_link_libraries(${T_NAME} PRIVATE nacre)
  endif()
  target_compile_options(${T_NAME} PRIVATE ${NACRE_WARNINGS})
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/engine/gpu)
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} ${T_ARGS} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set(env ${NACRE_TEST_ENV})
  if(T_CPU AND NACRE_SANITIZE)
    list(REMOVE_ITEM env "ASAN_OPTIONS=detect_leaks=0")
  endif()
  # The kind label (tests/tiers.cmake): CPU tests are unit tests, the rest need a Vulkan device.
  if(T_CPU)
    set(kind unit)
  else()
    set(kind gpu)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${env}" SKIP_RETURN_CODE 77 LABELS ${kind})
endfunction()

# The public headers as C++ (they are included by C++ tools and wrappers too).
nacre_add_test(NAME test_cxx_header SOURCES test_cxx_header.cpp test_cxx_header_c.c CPU)

# The installed library and nacre.pc are enough to build against.
set(NACRE_CONSUMER_FLAGS "")
if(NACRE_SANITIZE)
  set(NACRE_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR}
                              ${CMAKE_C_COMPILER} "${NACRE_CONSUMER_FLAGS}")
if(NACRE_SANITIZE)
  set_tests_properties(install PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# No #include goes up the folders' order (engine/layers.txt), even by path.
add_test(NAME check_layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_check_layers.sh ${PROJECT_SOURCE_DIR})

# One fragment per area, each owned by the code it tests.
foreach(frag material mesh image cli render variant stability ref bench view lightmap_uv embed scene phys)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${frag}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${frag}.cmake)
  endif()
endforeach()

# Named cases (-l, -t NAME, -p PREFIX) on one CPU test binary.
if(TARGET test_bench_metrics)
  add_test(NAME test_cases COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cases.sh $<TARGET_FILE:test_bench_metrics>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_cases PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}")
endif()

# The tiers: every test's kind label and the slow tier (tests/tiers.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/tiers.cmake)
