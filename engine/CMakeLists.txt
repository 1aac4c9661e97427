# The engine, bottom to top (docs/architecture.md draws it):
#   nacre_util   core/util.c: the sRGB curve, checked atomic writes, interrupts, input caps, the clock (nacre/util.h)
#   nacre_io     io/: the C++ island, OpenImageIO and tinygltf behind extern "C" (io/io.h)
#   nacre_core   core/: material files, meshes, images, the camera, the shaders' parameters; no Vulkan
#   nacre        gpu/: the Vulkan renderer (with the pure variant module, gpu/variant.c)
#   nacre_ref    ref/: the converged CPU reference renderer
set(NACRE_CORE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/core)
set(NACRE_GPU_DIR ${CMAKE_CURRENT_SOURCE_DIR}/gpu)
set(NACRE_IO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/io)

add_library(nacre_util STATIC core/util.c)
target_include_directories(nacre_util
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nacre_util PUBLIC m Threads::Threads)
target_compile_options(nacre_util PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_util PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(nacre_io STATIC io/io_err.cpp io/image_io.cpp io/image_png_check.cpp io/image_exr_check.cpp
  io/image_read.cpp io/image_write.cpp io/gltf_model.cpp io/gltf_io.cpp io/gltf_accessor.cpp
  io/gltf_scene.cpp)
# zlib: the PNG check in image_png_check.cpp inflates image data before libpng sees it.
find_package(ZLIB REQUIRED)
target_link_libraries(nacre_io PRIVATE PkgConfig::OIIO TinyGLTF::TinyGLTF ZLIB::ZLIB PUBLIC nacre_util)
target_compile_options(nacre_io PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(nacre_core STATIC
  core/error.c
  core/json_loc.c core/json_syntax.c core/json.c    # strict JSON with located tokens
  core/material_schema.c core/material_read.c        # the key table, the parser it drives
  core/material_validate.c core/material_write.c     # one validation, the writer
  core/material.c                                    # the material API, the summary
  core/text_file.c core/summary_buf.c                # JSON files read whole, relative paths; summaries
  core/mesh.c core/mesh_xform.c core/mesh_uv.c core/uv_atlas.c  # meshes, placed, their light-map UVs
  core/scene_read.c core/scene_build.c core/scene_gltf.c  # scene files: the walk, the loading, glTF materials
  core/scene.c core/scene_pick.c core/scene_summary.c     # the scene API, picking, the summary
  core/image.c core/camera.c
  core/params.c                                      # material + mesh + frame -> GPU blocks
  core/pyramid.c                                     # the light-map pyramid's levels
  core/map_pyramid.c)                                # Gaussian pyramids of blurred maps
target_include_directories(nacre_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${NACRE_CORE_DIR} ${NACRE_IO_DIR} ${PROJECT_SOURCE_DIR}/shaders ${JSMN_INCLUDE_DIR})
target_link_libraries(nacre_core PUBLIC nacre_io nacre_util m)
target_compile_options(nacre_core PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_core PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)

# Pipeline variants (gpu/variant.c): programs and pipeline keys as plain data, no Vulkan calls
# (only its headers for VkFormat values), so CPU tests link it without a device. An object
# library: its objects go into libnacre.a, so nothing new is installed.
add_library(nacre_variant OBJECT gpu/variant.c)
target_include_directories(nacre_variant
  PUBLIC ${NACRE_GPU_DIR} ${NACRE_CORE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(nacre_variant PUBLIC nacre_core Vulkan::Headers)
target_compile_options(nacre_variant PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_variant PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The Vulkan renderer.
add_library(nacre STATIC
  $<TARGET_OBJECTS:nacre_variant>
  gpu/context.c    # instance, device, validation messages
  gpu/memory.c     # buffers, images, uploads, read-backs
  gpu/texture.c    # the material's maps as 2D arrays
  gpu/pipeline.c   # the pipeline cache
  gpu/renderer.c   # the objects' shared targets, frames, read-backs
  gpu/object.c     # one object's resources: what its material needs on its mesh
  gpu/passes.c     # command recording per frame
  gpu/stats.c      # the stats JSON
  gpu/peak.c)      # the fetch-rate probe (nacre/bench.h)
add_dependencies(nacre nacre_shaders)
target_include_directories(nacre
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${NACRE_GPU_DIR} ${NACRE_CORE_DIR} ${NACRE_IO_DIR} ${NACRE_SPV_DIR}
          ${PROJECT_SOURCE_DIR}/shaders ${JSMN_INCLUDE_DIR})
target_link_libraries(nacre PUBLIC nacre_core PRIVATE Vulkan::Vulkan Threads::Threads m)
target_compile_options(nacre PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)

install(TARGETS nacre nacre_core nacre_io nacre_util ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nacre DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
file(RELATIVE_PATH NACRE_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(nacre.pc.in ${CMAKE_CURRENT_BINARY_DIR}/nacre.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nacre.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The converged CPU reference renderer (nacre/ref.h), when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ref/CMakeLists.txt)
  add_subdirectory(ref)
endif()
