# Light maps on any UV layout: light-map mode against normal-taps on the lm_*.gltf fixtures and
# (with --assets, skipped when ../shared/assets is absent) on every shared glTF.
nacre_add_test(NAME test_lightmap_uv SOURCES test_lightmap_uv.c)
nacre_add_test(NAME test_lightmap_uv_assets SOURCES test_lightmap_uv.c ARGS --assets)
# The real-asset corpus (tests/data/corpus.txt; tools/corpus.sh fetch; skipped when not fetched)
# and the shared assets in four views, with the table of docs/corpus.md.
nacre_add_test(NAME test_lightmap_uv_corpus SOURCES test_lightmap_uv.c ARGS --corpus)
foreach(t test_lightmap_uv test_lightmap_uv_assets test_lightmap_uv_corpus)
  target_link_libraries(${t} PRIVATE nacre_test_render)
endforeach()
# The UV analysis on the CPU (engine/mesh/mesh_uv.c, uv_atlas.c), and the reference's refusal.
nacre_add_test(NAME test_lightmap_uv_analysis SOURCES test_lightmap_uv_analysis.c CPU)
if(TARGET nacre_ref)
  target_link_libraries(test_lightmap_uv_analysis PRIVATE nacre_ref)
  target_compile_definitions(test_lightmap_uv_analysis PRIVATE NACRE_TEST_REF=1)
endif()
# tools/corpus.sh on a local package: fetch, idempotence, checksum mismatch, missing model, table.
add_test(NAME test_corpus_sh COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_corpus_sh.sh)
# Light across chart seams: no leak and no darkening beside a seam 2 texels wide under a blur of
# 14 texels, in every propagation, and the 40 dB check against normal-taps (lm_seam.gltf).
nacre_add_test(NAME test_lightmap_seam SOURCES test_lightmap_seam.c)
target_link_libraries(test_lightmap_seam PRIVATE nacre_test_render)
if(TARGET nacre_ref)
  target_link_libraries(test_lightmap_seam PRIVATE nacre_ref)
  target_compile_definitions(test_lightmap_seam PRIVATE NACRE_TEST_REF=1)
endif()
# Light-map coverage: conservative where the device offers it, else skirts; the conservative pass
# drawn under the rest changes no texel (engine/gpu/conservative.h).
nacre_add_test(NAME test_lightmap_coverage SOURCES test_lightmap_coverage.c)
target_link_libraries(test_lightmap_coverage PRIVATE nacre_test_render Vulkan::Vulkan)
if(TARGET nacre_cli)
  add_dependencies(test_lightmap_coverage nacre_cli)
endif()
