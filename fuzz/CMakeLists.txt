# Fuzzing. Every build replays the committed corpus (corpus/<target>/) through the targets'
# LLVMFuzzerTestOneInput as ordinary ctest cases (fuzz_corpus_<target>). With clang and
# -DNACRE_FUZZ=ON the libFuzzer executables fuzz_<target> are built too, with
# -fsanitize=fuzzer,address,undefined, and the engine's CPU libraries get coverage
# instrumentation. docs/stability.md has the commands and the record of the runs.
option(NACRE_FUZZ "Build the libFuzzer targets (clang only)" OFF)

set(NACRE_FUZZ_TARGETS material mesh texture scene scene_gltf)
set(fuzz_extra_material "")
set(fuzz_extra_scene "")
set(fuzz_extra_scene_gltf fuzz_tempfile.c)
set(fuzz_extra_mesh fuzz_tempfile.c)
set(fuzz_extra_texture fuzz_tempfile.c)

foreach(t ${NACRE_FUZZ_TARGETS})
  add_executable(fuzz_replay_${t} fuzz_${t}.c ${fuzz_extra_${t}} replay.c)
  target_link_libraries(fuzz_replay_${t} PRIVATE nacre_core)
  target_include_directories(fuzz_replay_${t} PRIVATE ${PROJECT_SOURCE_DIR}/engine/io)
  target_compile_options(fuzz_replay_${t} PRIVATE ${NACRE_WARNINGS})
  add_test(NAME fuzz_corpus_${t} COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # CPU only, so leak checking stays on under the sanitizers.
  set_tests_properties(fuzz_corpus_${t} PROPERTIES ENVIRONMENT "NACRE_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS unit)
endforeach()

if(NACRE_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "NACRE_FUZZ needs clang: configure with CC=clang CXX=clang++")
  endif()
  set(fuzz_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  # Coverage for the code under test; the sanitizers even when NACRE_SANITIZE is off.
  foreach(lib ${NACRE_CPU_LIBS})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${fuzz_san})
  endforeach()
  foreach(t ${NACRE_FUZZ_TARGETS})
    add_executable(fuzz_${t} fuzz_${t}.c ${fuzz_extra_${t}})
    target_link_libraries(fuzz_${t} PRIVATE nacre_core)
    target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR}/engine/io)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${fuzz_san})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${fuzz_san})
  endforeach()
endif()

nacre_check_labels(${CMAKE_CURRENT_SOURCE_DIR})   # tests/labels.cmake
