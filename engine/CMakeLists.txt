# The C++ island: OpenImageIO and tinygltf behind extern "C" (engine/io/io.h).
add_library(nacre_io STATIC io/image_io.cpp io/gltf_io.cpp io/gltf_accessor.cpp)
# zlib: the PNG check in image_io.cpp inflates image data before libpng sees it.
find_package(ZLIB REQUIRED)
target_link_libraries(nacre_io PRIVATE PkgConfig::OIIO TinyGLTF::TinyGLTF ZLIB::ZLIB)
target_include_directories(nacre_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(nacre_io PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# CPU-side core: material files, meshes, images, the orbit camera. No Vulkan, so CPU tests and
# tools (the reference renderer, engine/ref) use it alone.
add_library(nacre_core STATIC src/error.c src/util.c src/material.c src/mesh.c src/mesh_uv.c src/uv_atlas.c src/image.c src/camera.c)
target_include_directories(nacre_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/io ${JSMN_INCLUDE_DIR})
target_link_libraries(nacre_core PUBLIC nacre_io m)
target_compile_options(nacre_core PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_core PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)

# The Vulkan renderer.
add_library(nacre STATIC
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
