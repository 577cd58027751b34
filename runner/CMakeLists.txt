# runner: the one HIL runner (gateway + soft-PLC over loopback Modbus/TCP, or the offline plant),
# used by `hils run` and the integration tests.
add_library(hils_runner STATIC hil_runner.cc)
target_include_directories(hils_runner PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(hils_runner PUBLIC sim gateway plc_emulator hils_config fmt::fmt)
