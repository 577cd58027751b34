# sweep/ (hils_sweep): the spec and its errors, the grid, operability; the CLI on a small real
# sweep (reference cases of 20 s plant time and one soft-PLC case).
hils_add_test(spec_test LIBS hils_sweep)
hils_add_test(operability_test LIBS hils_sweep)
hils_add_test(sweep_cli_test LIBS hils_sweep)
target_compile_definitions(sweep_cli_test PRIVATE HILS_BIN="$<TARGET_FILE:hils>")
add_dependencies(sweep_cli_test hils)
