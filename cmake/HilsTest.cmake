# hils_add_test(name LIBS lib...): builds tests/<dir>/<name>.cc into an executable and
# registers each GoogleTest case with CTest. One line per test file, as MuJoCo does.
find_package(GTest REQUIRED)
include(GoogleTest)
function(hils_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests)
  # Labelled by the tests/ subfolder (gateway, sim, plc_emulator, ...): scripts/test.sh picks the
  # sanitizer build's subset by label.
  file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  string(REGEX REPLACE "/.*" "" label "${rel}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${label})
endfunction()

# hils_add_missing_dependency_test(name why): stands in for a test whose tool is missing, so the
# hole shows by name: a skip (77) on a developer's machine, a failure when CI=true.
function(hils_add_missing_dependency_test name why)
  add_test(NAME ${name} COMMAND ${CMAKE_SOURCE_DIR}/scripts/missing_dependency.sh "${why}")
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()
