# nacre_check_labels(DIR): every test defined in DIR has exactly one kind label (tests/tiers.cmake
# says what the kinds and tiers are). Included by the top-level CMakeLists before any folder, so
# each folder that adds tests (tools/, tests/, fuzz/) checks its own at its end.
function(nacre_check_labels dir)
  get_property(tests DIRECTORY ${dir} PROPERTY TESTS)
  foreach(t ${tests})
    get_test_property(${t} LABELS labels)
    set(kinds 0)
    foreach(k unit gpu x11 phys slurm)
      if(k IN_LIST labels)
        math(EXPR kinds "${kinds} + 1")
      endif()
    endforeach()
    if(NOT kinds EQUAL 1)
      message(FATAL_ERROR "test ${t} has labels '${labels}': it needs exactly one kind (tests/tiers.cmake)")
    endif()
  endforeach()
endfunction()
