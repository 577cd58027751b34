# Headless browser tests: Debian's chromium driven by playwright-core (no browser download; it is
# launched with executablePath /usr/bin/chromium). Not GoogleTest: each test is a node script
# registered with add_test. A script exits 77 (a clean CTest skip) when chromium or
# tests/web/node_modules is missing; scripts/setup.sh installs chromium, and the build runs
# `npm ci` here (package-lock.json pins playwright-core).
option(HILS_WEB_TESTS "Browser tests of the web view and the report (needs node, npm, chromium)" ON)
if(NOT HILS_WEB_TESTS)
  return()
endif()
find_program(HILS_NODE node)
find_program(HILS_NPM npm)
set(HILS_CHROMIUM /usr/bin/chromium CACHE FILEPATH "Chromium binary for the browser tests")
if(NOT HILS_NODE OR NOT HILS_NPM)
  message(STATUS "browser tests: node or npm not found; tests/web not registered")
  return()
endif()
if(NOT EXISTS ${HILS_CHROMIUM})
  message(STATUS "browser tests: ${HILS_CHROMIUM} not found; they will be skipped")
endif()

# playwright-core into tests/web/node_modules (gitignored), by npm ci when it does not match the
# lock file; a cheap check on every build (cmake/npm_ci.cmake: shared by all build dirs, locked).
add_custom_target(
  web_test_deps ALL
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR} -DNPM=${HILS_NPM}
          -P ${CMAKE_SOURCE_DIR}/cmake/npm_ci.cmake
  VERBATIM)

set(HILS_WEB_ARTIFACTS ${CMAKE_BINARY_DIR}/test-artifacts/web)
set(env
    HILS_BIN=$<TARGET_FILE:hils>
    HILS_SOURCE_DIR=${CMAKE_SOURCE_DIR}
    HILS_WEB_ARTIFACTS=${HILS_WEB_ARTIFACTS}
    HILS_WEB_ROOT=${CMAKE_BINARY_DIR}/web
    HILS_CHROMIUM=${HILS_CHROMIUM})
foreach(t report_page live_view)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.test.mjs)
    add_test(NAME web_${t} COMMAND ${HILS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/${t}.test.mjs
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    # RUN_SERIAL: software WebGL takes both cores of the 2-core box; beside it neither the
    # push-rate check here nor the gateway's realtime tests would measure what they mean to.
    set_tests_properties(web_${t} PROPERTIES ENVIRONMENT "${env}" SKIP_RETURN_CODE 77
                         TIMEOUT 240 LABELS web RUN_SERIAL TRUE)
  endif()
endforeach()
