# Installs playwright-core into tests/web/node_modules with `npm ci` when node_modules does not
# match package-lock.json (npm ci writes node_modules/.package-lock.json last; IS_NEWER_THAN is
# also true for equal times and a missing file). Every build dir shares the one node_modules and
# npm ci deletes it first, so it runs under an exclusive lock and only when needed: a second
# build dir finds node_modules current and leaves it alone. Run by tests/web/CMakeLists.txt as
#   cmake -DDIR=... -DNPM=... -P npm_ci.cmake
foreach(v DIR NPM)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "npm_ci.cmake: -D${v}=... missing")
  endif()
endforeach()
set(installed "${DIR}/node_modules/.package-lock.json")
if(EXISTS "${installed}" AND NOT "${DIR}/package-lock.json" IS_NEWER_THAN "${installed}")
  return()
endif()
file(LOCK "${DIR}/.npm.lock" GUARD PROCESS TIMEOUT 600 RESULT_VARIABLE lock_error)
if(lock_error)
  message(FATAL_ERROR "tests/web: cannot lock ${DIR}/.npm.lock: ${lock_error}")
endif()
if(NOT EXISTS "${installed}" OR "${DIR}/package-lock.json" IS_NEWER_THAN "${installed}")
  message(STATUS "tests/web: npm ci (playwright-core)")
  execute_process(COMMAND "${NPM}" ci --no-audit --no-fund --loglevel=error
                  WORKING_DIRECTORY "${DIR}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "tests/web: npm ci failed (${rc})")
  endif()
endif()
