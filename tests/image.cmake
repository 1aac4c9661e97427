# Images: sRGB, round trips, atomic writes, compare(), broken and hostile files.
nacre_add_test(NAME test_image SOURCES test_image.c CPU)
# Tone mapping, exposure and the supersampled resolve (engine/image/image_display.c).
nacre_add_test(NAME test_tonemap SOURCES test_tonemap.c CPU)
# The look-dev pictures' montage (tools/lookdev/tile.c, nacre-tile).
if(TARGET nacre_lookdev)
  nacre_add_test(NAME test_lookdev_tile SOURCES test_lookdev_tile.c CPU)
  target_link_libraries(test_lookdev_tile PRIVATE nacre_lookdev)
endif()
