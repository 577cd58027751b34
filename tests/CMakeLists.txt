# Tests mirror the source tree. Each subfolder registers its files with hils_add_test().
file(GLOB TEST_SUBDIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TEST_SUBDIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Style: every tracked C++ source is clang-formatted (.clang-format); CI runs it with the rest.
add_test(NAME style_clang_format COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_format.sh)
set_tests_properties(style_clang_format PROPERTIES SKIP_RETURN_CODE 77 LABELS style)
