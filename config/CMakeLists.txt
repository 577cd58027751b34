# hils_config: YAML loading with file:line errors, and the register-map model (on hils_modbus's
# tables, types and codec). Shared by sim, gateway and plc_emulator; it holds no physics.
file(GLOB HILS_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/loader/*.cc)
add_library(hils_config STATIC ${HILS_CONFIG_SOURCES})
target_include_directories(hils_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(hils_config PUBLIC hils_modbus yaml-cpp fmt::fmt)
