file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(hils ${APP_SOURCES})
target_link_libraries(hils PRIVATE hils_sweep hils_runner sim gateway plc_emulator hils_config CLI11::CLI11 fmt::fmt spdlog::spdlog)
