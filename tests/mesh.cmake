# Meshes: built-in shapes, the glTF fixture, broken glTF files; real-world files with --assets
# (skipped when ../shared/assets is absent).
nacre_add_test(NAME test_mesh SOURCES test_mesh.c CPU)
nacre_add_test(NAME test_mesh_assets SOURCES test_mesh.c CPU ARGS --assets)
# glTF geometry as the specification defines it: strips, fans, flat normals, no UV0, quantized,
# sparse, COLOR_0, samplers, required extensions (tests/data/geo from tools/fixture/gen_geo_fixture.c).
nacre_add_test(NAME test_gltf_geometry SOURCES test_gltf_geometry.c CPU)
if(TARGET draco::draco_static AND NACRE_STB_STATIC)
  target_compile_definitions(test_gltf_geometry PRIVATE NACRE_HAVE_DRACO=1)
endif()
# Every glTF 2.0 file of assimp-testmodels against tests/data/assimp_gltf2.txt (rendered or refused;
# skipped where the package is not in the corpus cache or installed).
nacre_add_test(NAME test_gltf_suite SOURCES test_gltf_suite.c)
target_link_libraries(test_gltf_suite PRIVATE nacre_test_render)
# Skins, morph targets and animations: the default pose, the channel sampler, clips posed onto the
# mesh with its light-map skirts (tests/data/anim from tools/fixture/gen_anim_fixture.c).
nacre_add_test(NAME test_anim SOURCES test_anim.c CPU)
# Skinning and morphing on the GPU (engine/gpu/skin.c) against the CPU's posing; --corpus: with
# assimp-testmodels' simple_skin and AnimatedMorphCube (77 where absent).
nacre_add_test(NAME test_skin SOURCES test_skin.c)
target_link_libraries(test_skin PRIVATE nacre_test_render)
nacre_add_test(NAME test_skin_corpus SOURCES test_skin.c ARGS --corpus)
target_link_libraries(test_skin_corpus PRIVATE nacre_test_render)
