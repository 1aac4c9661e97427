# nacre-tile (tools/lookdev/): the look-dev pictures' montage of nacre's and Cycles' images
# (tools/lookdev/pictures.sh). Image I/O and tone mapping only: no Vulkan.
add_library(nacre_lookdev STATIC ${CMAKE_CURRENT_SOURCE_DIR}/lookdev/tile.c)
target_include_directories(nacre_lookdev PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lookdev)
target_link_libraries(nacre_lookdev PUBLIC nacre_core)
target_compile_options(nacre_lookdev PRIVATE ${NACRE_WARNINGS})
add_executable(nacre_tile ${CMAKE_CURRENT_SOURCE_DIR}/lookdev/tile_main.c)
set_target_properties(nacre_tile PROPERTIES OUTPUT_NAME nacre-tile RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(nacre_tile PRIVATE nacre_lookdev)
target_compile_options(nacre_tile PRIVATE ${NACRE_WARNINGS})
