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
                     RESOURCE_LOCK local_slurm)

# hils sweep --engine slurm on that local Slurm (issue 15): a 12-case soft-PLC sweep as a job
# array and with the local engine, each case's timeseries.csv, scenario.yaml, plc_state.json and
# summary.json KPIs compared byte for byte. Skips where Slurm cannot start, unless CI=true.
# RESOURCE_LOCK: two clusters starting at once could pick the same free ports.
add_test(NAME sweep_slurm COMMAND tests/scripts/sweep_slurm_test.sh ${CMAKE_BINARY_DIR}
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(sweep_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500 LABELS "slurm;sweep"
                     RESOURCE_LOCK local_slurm)

# bench/soak.sh in its CI length (issue 14): a 3-minute quiet baseline, then 3 minutes of a
# realtime gateway + soft-PLC under two WebSocket viewers, four abusive Modbus clients, regmap
# watch and a good poller; judged after a 1-minute warm-up, RSS bound 2 MB. The loop-latency p99
# bound is max(3x, +10 ms: one PLC cycle) of the quiet run's here (2x in the hour-long run): on a
# shared 2-core CI machine the two runs see different background load. Little CPU, ~6.5 min wall.
add_test(NAME soak_ci
         COMMAND sh -c "test -x /usr/bin/python3 || exec scripts/missing_dependency.sh /usr/bin/python3; exec bench/soak.sh --minutes 3 --warmup-minutes 1 --quiet-minutes 3 --rss-mb 2 --p99-factor 3 --p99-floor-ms 10 --build \"$0\" --out \"$0/soak_ci\"" ${CMAKE_BINARY_DIR}
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# RUN_SERIAL: the quiet baseline and the loaded run must not see the rest of the suite's load.
set_tests_properties(soak_ci PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS soak RUN_SERIAL TRUE)
