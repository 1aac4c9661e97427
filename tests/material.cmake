# Material-file parser: valid files, every error class at its exact file:line:col.
nacre_add_test(NAME test_material SOURCES test_material.c CPU)
