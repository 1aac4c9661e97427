# nacre ref and nacre bench (issue 3); built when the reference library (engine/ref) is.
if(TARGET nacre_ref)
  target_sources(nacre_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_ref.c ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench.c
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench_opts.c ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench_report.c
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench_merge.c ${CMAKE_CURRENT_SOURCE_DIR}/bench/shard.c
    ${CMAKE_CURRENT_SOURCE_DIR}/bench/analysis.c ${CMAKE_CURRENT_SOURCE_DIR}/bench/csv.c ${CMAKE_CURRENT_SOURCE_DIR}/bench/family.c
    ${CMAKE_CURRENT_SOURCE_DIR}/bench/fetches.c ${CMAKE_CURRENT_SOURCE_DIR}/bench/measure.c
    ${CMAKE_CURRENT_SOURCE_DIR}/bench/metrics.c ${CMAKE_CURRENT_SOURCE_DIR}/bench/output.c
    ${CMAKE_CURRENT_SOURCE_DIR}/bench/physical.c
    ${CMAKE_CURRENT_SOURCE_DIR}/bench/plan.c ${CMAKE_CURRENT_SOURCE_DIR}/bench/plot.c
    ${CMAKE_CURRENT_SOURCE_DIR}/bench/progress.c ${CMAKE_CURRENT_SOURCE_DIR}/bench/reference.c
    ${CMAKE_CURRENT_SOURCE_DIR}/bench/util.c)
  target_link_libraries(nacre_cli PRIVATE nacre_ref)
  target_compile_definitions(nacre_cli PRIVATE NACRE_HAVE_REF)
endif()
