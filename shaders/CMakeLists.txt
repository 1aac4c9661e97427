# Offline SPIR-V: one custom command per shader with a depfile, so an edited include rebuilds
# it; each result is a C array header the engine embeds, so the binary runs from anywhere.
set(NACRE_SHADERS
  lightmap.vert lightmap.frag dilate.comp propagate.comp
  mesh.vert composite.frag gbuffer.frag composite.comp
  peak.vert peak.frag peak.comp)   # the fetch-rate probe of nacre bench --peak (engine/src/peak.c)
set(NACRE_SPV_DIR ${CMAKE_CURRENT_BINARY_DIR}/spv)
file(MAKE_DIRECTORY ${NACRE_SPV_DIR})
set(NACRE_SPV_HEADERS)
foreach(src ${NACRE_SHADERS})
  string(REPLACE "." "_" var ${src})
  string(REGEX REPLACE "^.*\\." "" stage ${src})
  set(out ${NACRE_SPV_DIR}/${var}.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -I${CMAKE_CURRENT_SOURCE_DIR}
            --vn nacre_spv_${var} --depfile ${out}.d -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${src}.glsl
            -S ${stage}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src}.glsl
    DEPFILE ${out}.d
    COMMENT "glslang ${src}"
    VERBATIM)
  list(APPEND NACRE_SPV_HEADERS ${out})
endforeach()
# Variants that differ in more than specialization constants can express: the storage format
# of the light maps (a format qualifier is part of the SPIR-V type). NAME SOURCE DEFINE.
set(NACRE_SHADER_VARIANTS
  "dilate_f32_comp dilate.comp NACRE_LM_F32"
  "propagate_f32_comp propagate.comp NACRE_LM_F32"
  "peak_hi_comp peak.comp NACRE_PEAK_HI"
  "peak_hi_frag peak.frag NACRE_PEAK_HI")
foreach(v ${NACRE_SHADER_VARIANTS})
  separate_arguments(parts UNIX_COMMAND "${v}")
  list(GET parts 0 var)
  list(GET parts 1 src)
  list(GET parts 2 def)
  string(REGEX REPLACE "^.*\\." "" stage ${src})
  set(out ${NACRE_SPV_DIR}/${var}.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -I${CMAKE_CURRENT_SOURCE_DIR} -D${def}
            --vn nacre_spv_${var} --depfile ${out}.d -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${src}.glsl -S ${stage}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src}.glsl
    DEPFILE ${out}.d
    COMMENT "glslang ${src} (${def})"
    VERBATIM)
  list(APPEND NACRE_SPV_HEADERS ${out})
endforeach()
add_custom_target(nacre_shaders DEPENDS ${NACRE_SPV_HEADERS})
set(NACRE_SPV_DIR ${NACRE_SPV_DIR} PARENT_SCOPE)
