# The C++ island: OpenImageIO and tinygltf behind extern "C" (engine/io/io.h).
add_library(nacre_io STATIC io/io_err.cpp io/image_io.cpp io/image_png_check.cpp io/image_exr_check.cpp
  io/image_read.cpp io/image_write.cpp io/gltf_io.cpp)
# zlib: the PNG check in image_png_check.cpp inflates image data before libpng sees it.
# nacre_core for nacre/util.h (the sRGB curve, the atomic rename); the two static libraries
# need each other, which CMake resolves by repeating them on the link line.
find_package(ZLIB REQUIRED)
target_link_libraries(nacre_io PRIVATE PkgConfig::OIIO TinyGLTF::TinyGLTF ZLIB::ZLIB nacre_core)
target_include_directories(nacre_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(nacre_io PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# CPU-side core: material files, meshes, images, the orbit camera, the shaders' parameters. No
# Vulkan, so CPU tests and tools (the reference renderer, engine/ref) use it alone.
add_library(nacre_core STATIC src/error.c src/util.c src/json.c src/json_syntax.c src/material.c src/material_schema.c src/material_read.c src/material_validate.c src/material_write.c src/mesh.c src/image.c src/camera.c src/params.c)
target_include_directories(nacre_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/io ${PROJECT_SOURCE_DIR}/shaders
          ${JSMN_INCLUDE_DIR})
target_link_libraries(nacre_core PUBLIC nacre_io m)
target_compile_options(nacre_core PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_core PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)

# Pipeline variants (src/variant.c): programs and pipeline keys as plain data, no Vulkan calls
# (only its headers for VkFormat values), so CPU tests link it without a device. An object
# library: its objects go into libnacre.a, so nothing new is installed.
add_library(nacre_variant OBJECT src/variant.c)
target_include_directories(nacre_variant
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(nacre_variant PUBLIC nacre_core Vulkan::Headers)
target_compile_options(nacre_variant PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_variant PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The Vulkan renderer.
add_library(nacre STATIC
  $<TARGET_OBJECTS:nacre_variant>
  src/context.c
  src/memory.c
  src/texture.c
  src/pipeline.c
  src/renderer.c
  src/passes.c
  src/stats.c
  src/peak.c)   # the fetch-rate probe (nacre/bench.h)
add_dependencies(nacre nacre_shaders)
target_include_directories(nacre
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/io ${NACRE_SPV_DIR}
          ${PROJECT_SOURCE_DIR}/shaders ${JSMN_INCLUDE_DIR})
target_link_libraries(nacre PUBLIC nacre_core PRIVATE Vulkan::Vulkan Threads::Threads m)
target_compile_options(nacre PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)

install(TARGETS nacre nacre_core nacre_io ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nacre DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
file(RELATIVE_PATH NACRE_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(nacre.pc.in ${CMAKE_CURRENT_BINARY_DIR}/nacre.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nacre.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The converged CPU reference renderer (nacre/ref.h), when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ref/CMakeLists.txt)
  add_subdirectory(ref)
endif()
