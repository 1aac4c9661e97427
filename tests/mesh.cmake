# Meshes: built-in shapes, the glTF fixture, broken glTF files; real-world files with --assets
# (skipped when ../shared/assets is absent).
nacre_add_test(NAME test_mesh SOURCES test_mesh.c CPU)
nacre_add_test(NAME test_mesh_assets SOURCES test_mesh.c CPU ARGS --assets)
