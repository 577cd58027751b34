hils_add_test(registers_test LIBS hils_modbus)
