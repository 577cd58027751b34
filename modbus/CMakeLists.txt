# hils_modbus: the one Modbus vocabulary (tables, data types, word order, the spec's function
# codes and quantity limits) and the register codec. Shared by config, gateway and plc_emulator;
# it depends on nothing but the standard library.
# Never add a modbus/modbus.h here: with the source root on the include path it would shadow
# libmodbus's <modbus/modbus.h>.
add_library(hils_modbus STATIC registers.cc)
target_include_directories(hils_modbus PUBLIC ${CMAKE_SOURCE_DIR})
