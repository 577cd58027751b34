# `npm ci` in DIR when DIR/node_modules does not match package-lock.json, then (with VITE_OUT)
# `vite build` into VITE_OUT. Run as a script by web/ (the front end) and tests/web/
# (playwright-core):
#   cmake -DDIR=... -DNODE=... -DNPM=... [-DVITE_OUT=...] -P cmake/npm_ci.cmake
# NODE's folder goes first on PATH, so npm and vite (`#!/usr/bin/env node`) run under that node
# (cmake/NodeToolchain.cmake), not under an older one the machine has.
# Every build dir shares DIR/node_modules, and npm ci deletes it first, so the whole script holds
# an exclusive lock on DIR/.npm.lock: one build's npm ci never runs under another's vite or
# browser test, and a build dir that finds node_modules current leaves it alone. npm ci writes
# node_modules/.package-lock.json last; IS_NEWER_THAN is also true for equal times and a missing
# file.
foreach(v DIR NODE NPM)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "npm_ci.cmake: -D${v}=... missing")
  endif()
endforeach()
get_filename_component(what "${DIR}" NAME)
get_filename_component(node_dir "${NODE}" DIRECTORY)
set(ENV{PATH} "${node_dir}:$ENV{PATH}")
set(installed "${DIR}/node_modules/.package-lock.json")
if(NOT DEFINED VITE_OUT AND EXISTS "${installed}"
   AND NOT "${DIR}/package-lock.json" IS_NEWER_THAN "${installed}")
  return()  # the cheap check on every build: nothing to do, no lock taken
endif()
file(LOCK "${DIR}/.npm.lock" GUARD PROCESS TIMEOUT 1200 RESULT_VARIABLE lock_error)
if(lock_error)
  message(FATAL_ERROR "${what}: cannot lock ${DIR}/.npm.lock: ${lock_error}")
endif()
if(NOT EXISTS "${installed}" OR "${DIR}/package-lock.json" IS_NEWER_THAN "${installed}")
  message(STATUS "${what}: npm ci")
  execute_process(COMMAND "${NPM}" ci --no-audit --no-fund --loglevel=error
                  WORKING_DIRECTORY "${DIR}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: npm ci failed (${rc})")
  endif()
endif()
if(DEFINED VITE_OUT)
  execute_process(COMMAND "${NODE}" node_modules/vite/bin/vite.js build --outDir "${VITE_OUT}"
                          --emptyOutDir
                          --logLevel warn
                  WORKING_DIRECTORY "${DIR}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: vite build failed (${rc})")
  endif()
endif()
