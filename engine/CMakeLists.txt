# The engine, one static library per folder, bottom to top (docs/architecture.md draws it). A
# library's own folder is its PUBLIC include directory, so it sees the internal headers of the
# libraries it links (those below it) and of none above it: an include that goes up does not
# compile, and tests/check_layers.sh checks every #include against the order in engine/layers.txt.
#   nacre_util      util/: the sRGB curve, checked atomic writes, interrupts, input caps, the clock,
#                   located errors, summaries
#   nacre_io        io/: the C++ island, OpenImageIO and tinygltf behind extern "C" (io/io.h)
#   nacre_json      json/: strict JSON with located tokens; JSON files read whole, relative paths
#   nacre_material  material/: the key table, the parser, the validation, the writer, the API
#   nacre_mesh      mesh/: meshes, placed, their light-map UVs and atlases
#   nacre_anim      anim/: glTF animations sampled and posed onto a mesh (nacre/anim.h)
#   nacre_image     image/: images, the Gaussian pyramids of blurred maps
#   nacre_params    params/: material + mesh + frame -> GPU blocks; the camera; light-map pyramids
#   nacre_scene     scene/: scene files: the walk, the loading, glTF materials, picking, summary
#   nacre           gpu/: the Vulkan renderer (with the pure variant module, gpu/variant.c)
#   nacre_ref       ref/: the converged CPU reference renderer
# shaders/shared.h (layouts read by C and GLSL) is the header-only nacre_layouts.
set(NACRE_GPU_DIR ${CMAKE_CURRENT_SOURCE_DIR}/gpu)

add_library(nacre_layouts INTERFACE)
target_include_directories(nacre_layouts INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaders>)

# nacre_engine_library(name folder SOURCES ... [DEPS lower libraries...] [PRIVATE_DEPS ...])
function(nacre_engine_library name folder)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${L_SOURCES})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${folder}>)
  target_link_libraries(${name} PUBLIC ${L_DEPS} PRIVATE ${L_PRIVATE_DEPS})
  target_compile_options(${name} PRIVATE ${NACRE_WARNINGS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

nacre_engine_library(nacre_util util SOURCES util/util.c util/error.c util/summary_buf.c DEPS m Threads::Threads)
# The public API: engine/include, and the two headers it shares with the shaders, which live at
# the bottom with the layouts (shaders/include/nacre: limits.h, material_keys.def) so that the
# shaders include nothing from above them; both install into include/nacre.
target_include_directories(nacre_util
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaders/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

find_package(ZLIB REQUIRED)
nacre_engine_library(nacre_io io
  SOURCES io/io_err.cpp io/image_io.cpp io/image_png_check.cpp io/image_exr_check.cpp
          io/image_read.cpp io/image_write.cpp io/gltf_model.cpp io/gltf_io.cpp io/gltf_accessor.cpp
          io/gltf_scene.cpp io/gltf_primitive.cpp io/gltf_pose.cpp io/gltf_rig.cpp io/gltf_rig_gpu.cpp
  DEPS nacre_util
  # zlib: the PNG check in image_png_check.cpp inflates image data before libpng sees it.
  PRIVATE_DEPS PkgConfig::OIIO TinyGLTF::TinyGLTF ZLIB::ZLIB)
# KHR_draco_mesh_compression through libdraco where libdraco-dev is installed (tools/setup.sh);
# without it a file that requires Draco is refused by name. libdraco.a carries its own tinygltf
# (built for Draco, with another layout) and the stb functions Debian's libtinygltf.so leaves to
# libstb: the linker pulls that copy in to resolve them (replacing libtinygltf's functions) unless
# stb comes first as a static library, whose objects it takes instead.
find_library(NACRE_STB_STATIC NAMES libstb.a)
set(NACRE_PC_DRACO_LIBS "")
if(TARGET draco::draco_static AND NACRE_STB_STATIC)
  target_sources(nacre_io PRIVATE io/gltf_draco.cpp)
  target_link_libraries(nacre_io PRIVATE ${NACRE_STB_STATIC} draco::draco_static)
  target_compile_definitions(nacre_io PRIVATE NACRE_HAVE_DRACO=1)
  set(NACRE_PC_DRACO_LIBS "-ltinygltf -l:libstb.a -l:libdraco.a")
  message(STATUS "nacre: Draco-compressed glTF through libdraco ${draco_VERSION}")
else()
  message(STATUS "nacre: libdraco-dev (or libstb.a) not found: Draco-compressed glTF files are refused by name")
endif()

nacre_engine_library(nacre_json json
  SOURCES json/json_loc.c json/json_syntax.c json/json.c  # strict JSON with located tokens
          json/text_file.c                                # JSON files read whole, relative paths
  DEPS nacre_util)
target_include_directories(nacre_json PRIVATE ${JSMN_INCLUDE_DIR})

nacre_engine_library(nacre_material material
  SOURCES material/material_schema.c material/material_read.c  # the key table, the parser it drives
          material/material_validate.c material/material_write.c  # one validation, the writer
          material/material.c                                   # the material API, the summary
          material/optics.c                                     # layers from optical coefficients
  DEPS nacre_json nacre_io nacre_util)

nacre_engine_library(nacre_mesh mesh
  SOURCES mesh/mesh.c mesh/mesh_convex.c mesh/mesh_xform.c mesh/mesh_uv.c mesh/uv_atlas.c mesh/uv_chart.c mesh/uv_skirt.c mesh/uv_seams.c  # meshes, placed, their light-map UVs
    mesh/mesh_uvgen.c  # UV0 where a glTF primitive has no TEXCOORD_0
  DEPS nacre_io nacre_util)

nacre_engine_library(nacre_anim anim
  SOURCES anim/anim_sample.c  # one channel sampled: LINEAR, STEP, CUBICSPLINE
          anim/anim.c         # nacre/anim.h: a glTF file's clips posed onto its mesh
          anim/anim_gpu.c     # what the GPU skin pass needs: the rig before its pose, a frame's palette
  DEPS nacre_mesh nacre_io nacre_util)

nacre_engine_library(nacre_image image
  SOURCES image/image.c        # nacre/image.h
          image/map_pyramid.c  # Gaussian pyramids of blurred maps
          image/image_display.c  # tone mapping, exposure, the supersampled resolve
          image/image_env.c      # an environment's irradiance as spherical harmonics
          image/image_env_spec.c # its prefiltered radiance and the split-sum table
          image/image_background.c # what --background puts behind the objects
  DEPS nacre_io nacre_util nacre_layouts)

nacre_engine_library(nacre_params params
  SOURCES params/params.c   # material + mesh + frame -> GPU blocks
          params/camera.c   # the orbit camera, light directions
          params/pyramid.c  # the light-map pyramid's levels
  DEPS nacre_material nacre_mesh nacre_util nacre_layouts)

nacre_engine_library(nacre_scene scene
  SOURCES scene/scene_read.c scene/scene_build.c scene/scene_gltf.c  # the walk, the loading, glTF materials
          scene/scene.c scene/scene_pick.c scene/scene_summary.c     # the API, picking, the summary
          scene/scene_texels.c                                       # light-map sizes: density, budget
          scene/scene_footprint.c                                    # light-map texels per pixel in a view
  DEPS nacre_params nacre_image nacre_material nacre_mesh nacre_json nacre_io nacre_util)

# Everything below the GPU, for the tools and tests that need no Vulkan (not installed: the
# libraries themselves are).
set(NACRE_CPU_LIBS nacre_scene nacre_params nacre_image nacre_anim nacre_mesh nacre_material nacre_json nacre_io nacre_util
    PARENT_SCOPE)
add_library(nacre_core INTERFACE)
target_link_libraries(nacre_core INTERFACE nacre_scene nacre_params nacre_image nacre_anim nacre_mesh nacre_material nacre_json
                      nacre_io nacre_util)

# Pipeline variants (gpu/variant.c): programs and pipeline keys as plain data, no Vulkan calls
# (only its headers for VkFormat values), so CPU tests link it without a device. An object
# library: its objects go into libnacre.a, so nothing new is installed.
add_library(nacre_variant OBJECT gpu/variant.c gpu/conservative.c) # + the light maps' coverage decision
target_include_directories(nacre_variant
  PUBLIC ${NACRE_GPU_DIR})
target_link_libraries(nacre_variant PUBLIC nacre_params Vulkan::Headers)
target_compile_options(nacre_variant PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_variant PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The Vulkan renderer.
add_library(nacre STATIC
  $<TARGET_OBJECTS:nacre_variant>
  gpu/vk_result.c  # VkResult names for messages
  gpu/context.c    # instance, device, validation messages
  gpu/queue.c      # the queue and one-shot pool shared by threads
  gpu/conservative_probe.c # what the device offers for conservative light-map coverage
  gpu/memory.c     # buffers, images, uploads, read-backs
  gpu/texture.c    # the material's maps as 2D arrays
  gpu/pipeline.c   # the pipeline cache
  gpu/pipeline_cache.c # the driver's pipeline cache on disk
  gpu/renderer.c   # the objects' shared targets, frames, read-backs
  gpu/object.c     # one object's resources: what its material needs on its mesh
  gpu/object_update.c # a new material on an object in place: numbers without reloads
  gpu/env.c        # the environment's specular images, made only for frames that have one
  gpu/passes.c     # command recording per frame
  gpu/stage.c      # light maps built over several frames
  gpu/pass_band.c  # ... and their passes in bands of rows
  gpu/pass_rows.c  # a frame's composite in a band of rows
  gpu/skin.c       # the skin pass: skinning and morphing before the light maps
  gpu/pass_shadow.c # shadow maps: resources, light-space fits, the depth pass
  gpu/stats.c      # the stats JSON
  gpu/peak.c)      # the fetch-rate probe (nacre/bench.h)
add_dependencies(nacre nacre_shaders)
target_include_directories(nacre
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${NACRE_GPU_DIR} ${NACRE_SPV_DIR})
target_link_libraries(nacre PUBLIC nacre_scene nacre_image nacre_params nacre_anim nacre_mesh nacre_material nacre_io nacre_util
                      PRIVATE Vulkan::Vulkan Threads::Threads m)
target_compile_options(nacre PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)

install(TARGETS nacre nacre_scene nacre_params nacre_image nacre_anim nacre_mesh nacre_material nacre_json nacre_io
                nacre_util ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nacre ${PROJECT_SOURCE_DIR}/shaders/include/nacre DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
file(RELATIVE_PATH NACRE_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(nacre.pc.in ${CMAKE_CURRENT_BINARY_DIR}/nacre.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nacre.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The converged CPU reference renderer (nacre/ref.h), when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ref/CMakeLists.txt)
  add_subdirectory(ref)
endif()
