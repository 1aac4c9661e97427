# Offline SPIR-V: one custom command per module of programs.def (the one list of modules and
# programs), with a depfile, so an edited include rebuilds it; each result is a C array header
# the engine embeds, so the binary runs from anywhere.
set(NACRE_SPV_DIR ${CMAKE_CURRENT_BINARY_DIR}/spv)
file(MAKE_DIRECTORY ${NACRE_SPV_DIR})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/programs.def)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/programs.def rows REGEX "^NACRE_MODULE\\(")
set(NACRE_SPV_HEADERS)
set(NACRE_SPV_USES)
foreach(row ${rows})
  if(NOT row MATCHES "^NACRE_MODULE\\( *([a-z0-9_]+), *([a-z0-9_]+\\.(vert|frag|comp)), *([A-Z0-9_]*), *([a-z]+) *\\)")
    message(FATAL_ERROR "programs.def: cannot read \"${row}\"")
  endif()
  set(var ${CMAKE_MATCH_1})
  set(src ${CMAKE_MATCH_2})
  set(stage ${CMAKE_MATCH_3})
  set(def ${CMAKE_MATCH_4})
  set(use ${CMAKE_MATCH_5})
  set(out ${NACRE_SPV_DIR}/${var}.h)
  set(defflag)
  set(note)
  if(def)
    set(defflag -D${def})
    set(note " (${def})")
  endif()
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -I${CMAKE_CURRENT_SOURCE_DIR}
            -I${CMAKE_CURRENT_SOURCE_DIR}/include ${defflag}
            --vn nacre_spv_${var} --depfile ${out}.d -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${src}.glsl
            -S ${stage}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src}.glsl
    DEPFILE ${out}.d
    COMMENT "glslang ${src}${note}"
    VERBATIM)
  list(APPEND NACRE_SPV_HEADERS ${out})
  list(APPEND NACRE_SPV_USES ${use})
  string(APPEND spv_includes_${use} "#include \"${var}.h\"\n")
endforeach()
# One header per use gathering its modules' arrays (they are definitions, so one translation
# unit includes each): spv_program.h for pipeline.c, spv_peak.h for peak.c.
list(REMOVE_DUPLICATES NACRE_SPV_USES)
foreach(use ${NACRE_SPV_USES})
  file(CONFIGURE OUTPUT ${NACRE_SPV_DIR}/spv_${use}.h
       CONTENT "/* Generated from shaders/programs.def: the modules used by ${use}. */\n#pragma once\n${spv_includes_${use}}")
endforeach()
add_custom_target(nacre_shaders DEPENDS ${NACRE_SPV_HEADERS})
set(NACRE_SPV_DIR ${NACRE_SPV_DIR} PARENT_SCOPE)
