# Numerical stability and hostile input (docs/stability.md). GPU tests on lavapipe with
# validation on: extreme views and normal maps, extreme depths, opacities, blur radii, light-map
# and texture sizes, the half-float error growth, and the consistency of splitting layers.
set(NACRE_STABILITY_TESTS view extreme halffloat consistency)
foreach(t ${NACRE_STABILITY_TESTS})
  nacre_add_test(NAME test_stability_${t} SOURCES test_stability_${t}.c)
  target_link_libraries(test_stability_${t} PRIVATE nacre_test_stability)
endforeach()

# Hostile input through the CLI and the API (CPU only: leak checking stays on under ASan).
nacre_add_test(NAME test_stability_hostile SOURCES test_stability_hostile.c CPU ARGS $<TARGET_FILE:nacre_cli>)
add_dependencies(test_stability_hostile nacre_cli)
# The checked atomic writer and the input caps through the API (issue 24).
nacre_add_test(NAME test_atomic_write SOURCES test_atomic_write.c CPU)
