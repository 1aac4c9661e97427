# The glTF test fixture generator. tests/data/fixture.gltf and tests/data/lm_*.gltf are
# committed; rebuild them with
#   cmake --build <build> --target nacre_fixture
add_executable(nacre_gen_fixture gen_fixture.c)
target_link_libraries(nacre_gen_fixture PRIVATE m)
target_compile_options(nacre_gen_fixture PRIVATE ${NACRE_WARNINGS})
add_custom_target(nacre_fixture
  COMMAND nacre_gen_fixture ${PROJECT_SOURCE_DIR}/tests/data/fixture.gltf
  COMMAND nacre_gen_fixture --lightmap-uv ${PROJECT_SOURCE_DIR}/tests/data
  COMMENT "Writing tests/data/fixture.gltf and tests/data/lm_*.gltf")
