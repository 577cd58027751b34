# Live web view front end (issue 5, docs/web_view.md): web/ sources bundled by vite into
# ${CMAKE_BINARY_DIR}/web (= HILS_WEB_ROOT), which `hils gateway --http` serves. Needs node and
# npm (packages from the npm registry, pinned by package-lock.json); without them the view is
# skipped with a warning and the gateway serves its fallback page.
#
# This directory's CMake binary dir must not be ${CMAKE_BINARY_DIR}/web (vite empties that), so
# the top level adds it as add_subdirectory(web web-cmake).
option(HILS_BUILD_WEB "Bundle the live web view with npm/vite" ON)
if(NOT HILS_BUILD_WEB)
  return()
endif()

# node and npm: cmake/NodeToolchain.cmake (the pinned pair in toolchain/node, else PATH's).
if(HILS_NODE_MISSING)
  message(WARNING "${HILS_NODE_MISSING}: the live web view is not built "
                  "(hils gateway --http serves its fallback page)")
  return()
endif()

set(WEB_SRC ${CMAKE_CURRENT_SOURCE_DIR})
set(WEB_OUT ${CMAKE_BINARY_DIR}/web)
if(WEB_OUT STREQUAL CMAKE_CURRENT_BINARY_DIR)
  message(FATAL_ERROR "web/: add it with a binary dir other than ${WEB_OUT} (vite empties it)")
endif()

# npm ci (when node_modules does not match the lock file) and vite build, under a lock that
# every build dir shares: they all install into the one web/node_modules (cmake/npm_ci.cmake).
file(GLOB_RECURSE WEB_SOURCES CONFIGURE_DEPENDS ${WEB_SRC}/src/* ${WEB_SRC}/public/*)
set(VITE_STAMP ${CMAKE_CURRENT_BINARY_DIR}/vite_build.stamp)
add_custom_command(
  OUTPUT ${VITE_STAMP}
  COMMAND ${CMAKE_COMMAND} -DDIR=${WEB_SRC} -DVITE_OUT=${WEB_OUT} -DNODE=${HILS_NODE} -DNPM=${HILS_NPM}
          -P ${CMAKE_SOURCE_DIR}/cmake/npm_ci.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${VITE_STAMP}
  DEPENDS ${WEB_SOURCES} ${WEB_SRC}/index.html ${WEB_SRC}/vite.config.js
          ${WEB_SRC}/package.json ${WEB_SRC}/package-lock.json
          ${CMAKE_SOURCE_DIR}/cmake/npm_ci.cmake
  WORKING_DIRECTORY ${WEB_SRC}
  COMMENT "web: npm ci if needed, vite build -> ${WEB_OUT}"
  VERBATIM)
add_custom_target(hils_web ALL DEPENDS ${VITE_STAMP})
