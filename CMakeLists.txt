cmake_minimum_required(VERSION 3.20)
project(nacre VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

# Warnings are errors for developers and CI (the dev and asan presets, tools/build.sh with
# NACRE_WERROR=ON, .ci/run), not for users: a newer compiler's new warning must not stop a build.
option(NACRE_WERROR "Treat warnings as errors" OFF)
option(NACRE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NACRE_BUILD_TESTS "Build the tests" ON)

include(GNUInstallDirs)
# POSIX (clock_gettime, getpid, rename semantics) on top of strict C11.
add_compile_definitions(_POSIX_C_SOURCE=200809L)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Vulkan REQUIRED)
# OpenImageIO's CMake config is broken on Debian 12; pkg-config works.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(TinyGLTF REQUIRED)
# Optional: KHR_draco_mesh_compression (engine/io/gltf_draco.cpp), its fixture and its test.
find_package(draco CONFIG QUIET)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_path(JSMN_INCLUDE_DIR jsmn.h REQUIRED)

set(NACRE_WARNINGS -Wall -Wextra)
if(NACRE_WERROR)
  list(APPEND NACRE_WARNINGS -Werror)
endif()
if(NACRE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(tests/labels.cmake)   # nacre_check_labels: every test has a tier kind
add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(tools)
if(NACRE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(EXISTS ${PROJECT_SOURCE_DIR}/fuzz/CMakeLists.txt)
    add_subdirectory(fuzz)   # fuzz targets (clang) and corpus replay as ctest cases
  endif()
endif()
