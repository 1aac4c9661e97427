# nacre ref and nacre bench (issue 3); built when the reference library (engine/ref) is. The
# bench's work is the library nacre_bench (tools/bench/); tools/cli/cli_bench*.c is the command.
if(TARGET nacre_ref)
  add_library(nacre_bench STATIC bench/shard.c bench/analysis.c bench/csv.c bench/family.c bench/fetches.c
    bench/measure.c bench/metrics.c bench/ciede2000.c bench/output.c bench/physical.c bench/plan.c bench/plot.c bench/progress.c
    bench/reference.c bench/sweep.c bench/util.c
    bench/anim.c)
  target_include_directories(nacre_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  target_link_libraries(nacre_bench PUBLIC nacre_phys nacre_ref nacre m)
  target_compile_options(nacre_bench PRIVATE ${NACRE_WARNINGS})
  target_sources(nacre_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_ref.c ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench.c
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench_opts.c ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench_report.c
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench_merge.c ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench_anim.c
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench_shadow.c
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench_compare.c ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_bench_env.c)
  target_link_libraries(nacre_cli PRIVATE nacre_bench nacre_ref)
  target_compile_definitions(nacre_cli PRIVATE NACRE_HAVE_REF)
endif()
