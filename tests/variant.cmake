# Pipeline variants, CPU only: keys against each program's embedded SPIR-V (no device).
nacre_add_test(NAME test_variant SOURCES test_variant.c spirv_uses.c CPU)
target_link_libraries(test_variant PRIVATE nacre_variant)
target_include_directories(test_variant PRIVATE ${NACRE_SPV_DIR})
add_dependencies(test_variant nacre_shaders)
# Conservative light-map coverage, CPU only: the decision and the pipeline chain (no device).
nacre_add_test(NAME test_conservative SOURCES test_conservative.c CPU)
target_link_libraries(test_conservative PRIVATE nacre_variant)
