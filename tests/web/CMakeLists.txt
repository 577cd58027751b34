# Headless browser tests: Debian's chromium driven by playwright-core (no browser download; it is
# launched with executablePath /usr/bin/chromium). Not GoogleTest: each test is a node script
# registered with add_test. A script exits 77 (a CTest skip) when chromium, pymodbus or
# tests/web/node_modules is missing, and 1 when CI=true (lib.mjs: in CI a missing tool fails);
# scripts/setup.sh installs them, and the build runs `npm ci` here (package-lock.json pins
# playwright-core). Node and npm: cmake/NodeToolchain.cmake.
option(HILS_WEB_TESTS "Browser tests of the web view and the report (needs node, npm, chromium)" ON)
if(NOT HILS_WEB_TESTS)
  return()
endif()
set(HILS_CHROMIUM /usr/bin/chromium CACHE FILEPATH "Chromium binary for the browser tests")
set(web_tests report_page live_view)
if(HILS_NODE_MISSING)
  # Registered all the same, so the hole shows: a skip here, a failure in CI (CI=true).
  message(STATUS "browser tests: ${HILS_NODE_MISSING}")
  foreach(t ${web_tests})
    hils_add_missing_dependency_test(web_${t} "${HILS_NODE_MISSING}")
  endforeach()
  return()
endif()
if(NOT EXISTS ${HILS_CHROMIUM})
  message(STATUS "browser tests: ${HILS_CHROMIUM} not found; they will be skipped")
endif()

# playwright-core into tests/web/node_modules (gitignored), by npm ci when it does not match the
# lock file; a cheap check on every build (cmake/npm_ci.cmake: shared by all build dirs, locked).
add_custom_target(
  web_test_deps ALL
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR} -DNODE=${HILS_NODE} -DNPM=${HILS_NPM}
          -P ${CMAKE_SOURCE_DIR}/cmake/npm_ci.cmake
  VERBATIM)

set(HILS_WEB_ARTIFACTS ${CMAKE_BINARY_DIR}/test-artifacts/web)
set(env
    HILS_BIN=$<TARGET_FILE:hils>
    HILS_SOURCE_DIR=${CMAKE_SOURCE_DIR}
    HILS_WEB_ARTIFACTS=${HILS_WEB_ARTIFACTS}
    HILS_WEB_ROOT=${CMAKE_BINARY_DIR}/web
    HILS_CHROMIUM=${HILS_CHROMIUM}
    "PATH=${HILS_NODE_BIN_DIR}:$ENV{PATH}")
foreach(t ${web_tests})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.test.mjs)
    add_test(NAME web_${t} COMMAND ${HILS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/${t}.test.mjs
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    # RUN_SERIAL: software WebGL takes both cores of the 2-core box; beside it neither the
    # push-rate check here nor the gateway's realtime tests would measure what they mean to.
    set_tests_properties(web_${t} PROPERTIES ENVIRONMENT "${env}" SKIP_RETURN_CODE 77
                         TIMEOUT 240 LABELS web RUN_SERIAL TRUE)
  endif()
endforeach()
