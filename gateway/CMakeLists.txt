# gateway: the plant's register image over Modbus/TCP. Depends on sim's public plant interface.
file(GLOB_RECURSE GATEWAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gateway STATIC ${GATEWAY_SOURCES} ${CMAKE_SOURCE_DIR}/cmake/empty.cc)
target_include_directories(gateway PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gateway PUBLIC sim hils_config hils_modbus Boost::boost Threads::Threads fmt::fmt spdlog::spdlog)
