# nacre bench: its CPU parts (metrics, fetch model, layer family), and the quick sweep end to
# end with its CSV checked (the CI smoke test; it needs `nacre bench`, built with nacre_ref).
set(NACRE_BENCH_DIR ${PROJECT_SOURCE_DIR}/tools/bench)
nacre_add_test(NAME test_bench_metrics CPU SOURCES test_bench_metrics.c
  ${NACRE_BENCH_DIR}/metrics.c ${NACRE_BENCH_DIR}/ciede2000.c ${NACRE_BENCH_DIR}/fetches.c ${NACRE_BENCH_DIR}/family.c)
target_include_directories(test_bench_metrics PRIVATE ${PROJECT_SOURCE_DIR}/tools)
if(TARGET nacre_ref)
  # The checker splits the CSV with the bench's own reader (tools/bench/csv.c).
  add_executable(test_bench_csv test_bench_csv.c ${NACRE_BENCH_DIR}/csv.c)
  target_link_libraries(test_bench_csv PRIVATE nacre_testlib)
  target_include_directories(test_bench_csv PRIVATE ${NACRE_BENCH_DIR})
  target_compile_options(test_bench_csv PRIVATE ${NACRE_WARNINGS})
  add_test(NAME bench_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bench.sh $<TARGET_FILE:nacre_cli>
           $<TARGET_FILE:test_bench_csv> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(bench_quick PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" TIMEOUT 600)
endif()
if(TARGET nacre_ref)
  # --env compare at a tiny size: both rows, the environment's and shadows' targets in one only.
  add_test(NAME bench_env COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_env.sh $<TARGET_FILE:nacre_cli>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(bench_env PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" TIMEOUT 300)
endif()
if(TARGET nacre_ref)
  # The sharded sweep equals the one-process run: shards as processes, and as a Slurm array job
  # on a single-node Slurm started by the test (skipped where it cannot start; needs root).
  add_executable(bench_csv_same bench_csv_same.c ${NACRE_BENCH_DIR}/csv.c)
  target_include_directories(bench_csv_same PRIVATE ${NACRE_BENCH_DIR})
  target_compile_options(bench_csv_same PRIVATE ${NACRE_WARNINGS})
  add_test(NAME bench_shard COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_shard.sh $<TARGET_FILE:nacre_cli>
           $<TARGET_FILE:bench_csv_same> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME bench_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_slurm.sh $<TARGET_FILE:nacre_cli>
           $<TARGET_FILE:bench_csv_same> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(bench_shard bench_slurm PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" TIMEOUT 600)
  set_tests_properties(bench_slurm PROPERTIES SKIP_RETURN_CODE 77)
endif()
if(TARGET nacre_ref)
  # --phys: the error against the physical reference too (tools/phys); the sweeps skip (77)
  # without Blender, the refusals before measuring run everywhere.
  add_test(NAME bench_phys COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_phys.sh $<TARGET_FILE:nacre_cli>
           $<TARGET_FILE:bench_csv_same> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(bench_phys PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
