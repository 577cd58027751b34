# Bundles the live web view: `npm ci` when web/node_modules does not match package-lock.json,
# then `vite build` into WEB_OUT. Run by web/CMakeLists.txt as
#   cmake -DWEB_SRC=... -DWEB_OUT=... -DNPM=... -DNPX=... -P build_web.cmake
# Every build dir shares the one web/node_modules, so both steps hold an exclusive lock on
# web/.npm.lock: one build's `npm ci` (which deletes node_modules first) never runs under
# another build's vite, and a build dir that finds node_modules current does not reinstall it.
foreach(v WEB_SRC WEB_OUT NPM NPX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "build_web.cmake: -D${v}=... missing")
  endif()
endforeach()

file(LOCK "${WEB_SRC}/.npm.lock" GUARD PROCESS TIMEOUT 1200 RESULT_VARIABLE lock_error)
if(lock_error)
  message(FATAL_ERROR "web: cannot lock ${WEB_SRC}/.npm.lock: ${lock_error}")
endif()

# npm ci writes node_modules/.package-lock.json last; it is current when newer than the lock
# file (IS_NEWER_THAN is also true for equal times and for a missing file).
set(installed "${WEB_SRC}/node_modules/.package-lock.json")
if(NOT EXISTS "${installed}" OR "${WEB_SRC}/package-lock.json" IS_NEWER_THAN "${installed}")
  message(STATUS "web: npm ci")
  execute_process(COMMAND "${NPM}" ci --no-audit --no-fund WORKING_DIRECTORY "${WEB_SRC}"
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "web: npm ci failed (${rc})")
  endif()
endif()

execute_process(COMMAND "${NPX}" --no-install vite build --outDir "${WEB_OUT}" --emptyOutDir
                        --logLevel warn
                WORKING_DIRECTORY "${WEB_SRC}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "web: vite build failed (${rc})")
endif()
