# Images: sRGB, round trips, atomic writes, compare(), broken and hostile files.
nacre_add_test(NAME test_image SOURCES test_image.c CPU)
