# scripts/validation_tables.py (the tables of docs/validation.md): its helpers against closed
# forms, its errors, and one section end to end against the frequency domain.
add_test(NAME validation_tables_script
         COMMAND sh -c "test -x /usr/bin/python3 || exec scripts/missing_dependency.sh /usr/bin/python3; exec /usr/bin/python3 tests/scripts/validation_tables_test.py \"$0\"" ${CMAKE_BINARY_DIR}
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(validation_tables_script PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# scripts/slurm_local.sh: a private single-node Slurm (munge, slurmctld, slurmd) runs a 4-task
# job array and stops with nothing left. Skips where Slurm cannot start, unless CI=true.
add_test(NAME slurm_local_script COMMAND tests/scripts/slurm_local_test.sh
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(slurm_local_script PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS slurm
                     RUN_SERIAL TRUE)
