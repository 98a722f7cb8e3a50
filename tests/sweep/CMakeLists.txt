# sweeps through Snakemake, here and on a one-node Slurm (each skips, with the reason, when
# what it needs is not installed or cannot start)
add_test(NAME sweep_local COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_local.sh $<TARGET_FILE:ovallab> ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep_local PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
add_test(NAME sweep_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm.sh $<TARGET_FILE:ovallab> ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep_slurm PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
