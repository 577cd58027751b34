# plc_emulator: the soft-PLC (IEC 61131-3 ST engine and scan runtime). Speaks Modbus only:
# depends on neither sim nor gateway.
file(GLOB_RECURSE PLC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(plc_emulator STATIC ${PLC_SOURCES} ${CMAKE_SOURCE_DIR}/cmake/empty.cc)
target_include_directories(plc_emulator PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(plc_emulator PUBLIC hils_config hils_modbus PkgConfig::MODBUS Threads::Threads fmt::fmt)
