# nacre_gentex: the procedural, reproducible generator of materials/textures/*.png.
find_package(ZLIB REQUIRED)
set(gentex_dir ${CMAKE_CURRENT_LIST_DIR})
add_executable(nacre_gentex ${gentex_dir}/main.c ${gentex_dir}/png.c ${gentex_dir}/noise.c ${gentex_dir}/image.c
  ${gentex_dir}/heart.c ${gentex_dir}/skin.c ${gentex_dir}/alien.c ${gentex_dir}/jelly.c ${gentex_dir}/deep.c)
target_link_libraries(nacre_gentex PRIVATE ZLIB::ZLIB m)
# No FMA contraction: the PNGs must come out byte-identical wherever this is built. -O2 even
# in Debug builds keeps the reproducibility test quick; optimisation does not change the bytes
# (no -ffast-math, so IEEE double arithmetic is evaluated as written).
target_compile_options(nacre_gentex PRIVATE ${NACRE_WARNINGS} -ffp-contract=off -O2)

# Rewrites the committed textures; commit the result.
add_custom_target(regen-textures
  COMMAND nacre_gentex ${PROJECT_SOURCE_DIR}/materials/textures
  DEPENDS nacre_gentex
  COMMENT "Regenerating materials/textures/*.png"
  VERBATIM)

# The committed PNGs must be exactly what the generator makes. enable_testing() is called by the
# top-level CMakeLists only after tools/ is added; calling it here first is harmless.
if(NACRE_BUILD_TESTS)
  enable_testing()
  add_test(NAME textures_reproducible
           COMMAND nacre_gentex --check ${PROJECT_SOURCE_DIR}/materials/textures)
  # The check must be able to fail: in a directory without the textures (this one) every
  # texture is reported missing, on the failure path's summary line.
  add_test(NAME textures_check_detects_missing
           COMMAND nacre_gentex --check ${CMAKE_CURRENT_LIST_DIR})
  set_tests_properties(textures_check_detects_missing PROPERTIES
    PASS_REGULAR_EXPRESSION "heart_membrane.png: missing.*nacre_gentex: [0-9]+ problem")
  set_tests_properties(textures_reproducible textures_check_detects_missing PROPERTIES LABELS unit)
endif()
