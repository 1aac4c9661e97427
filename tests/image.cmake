# Images: sRGB, round trips, atomic writes, compare(), broken and hostile files.
nacre_add_test(NAME test_image SOURCES test_image.c CPU)
# Tone mapping, exposure and the supersampled resolve (engine/image/image_display.c).
nacre_add_test(NAME test_tonemap SOURCES test_tonemap.c CPU)
