# Material-file parser: valid files, every error class at its exact file:line:col.
nacre_add_test(NAME test_material SOURCES test_material.c CPU)
# docs/materials.md lists exactly the key table's keys, types, defaults, ranges and units.
nacre_add_test(NAME test_material_docs SOURCES test_material_docs.c CPU)
# What the key rows make beyond the parser: the GPU copies, the summary parts.
nacre_add_test(NAME test_material_keys SOURCES test_material_keys.c CPU)
target_include_directories(test_material_keys PRIVATE ${PROJECT_SOURCE_DIR}/shaders)
# Layers from optical coefficients (nacre/optics.h): each formula against a numerical solution,
# the limits, the Gaussian fit, a scattering gap's derived GPU values, no change without sigma_s.
nacre_add_test(NAME test_optics SOURCES test_optics.c CPU)
target_include_directories(test_optics PRIVATE ${PROJECT_SOURCE_DIR}/shaders)
# The two-flux slab against a Monte Carlo random walk in the same medium (docs/physics.md 13.3).
nacre_add_test(NAME test_optics_transport SOURCES test_optics_transport.c CPU)
