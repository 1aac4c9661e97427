# The converged CPU reference renderer (nacre/ref.h): C11 and pthreads on top of nacre_params, no
# Vulkan, so CPU-only tests and tools can link it alone.
add_library(nacre_ref STATIC ref.c ref_tex.c ref_bvh.c ref_disc.c ref_pool.c ref_light.c ref_pixel.c ref_lightmap_data.c
            ref_lightmap.c ref_shade.c)
target_include_directories(nacre_ref
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacre_ref PUBLIC nacre_params nacre_image nacre_mesh nacre_io nacre_util Threads::Threads m)
target_compile_options(nacre_ref PRIVATE ${NACRE_WARNINGS})
set_target_properties(nacre_ref PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)
install(TARGETS nacre_ref ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
