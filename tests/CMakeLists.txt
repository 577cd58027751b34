# Tests mirror the source tree. Each subfolder registers its files with hils_add_test().
# HILS_TEST_DIRS (a list of subfolder names) builds only those: the sanitizer build's subset
# (scripts/sanitize_build.sh says which and why); empty, the default, builds every folder.
set(HILS_TEST_DIRS "" CACHE STRING "tests/ subfolders to build (empty = all)")
file(GLOB TEST_SUBDIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TEST_SUBDIRS})
  get_filename_component(dir_name ${dir} NAME)
  if(HILS_TEST_DIRS AND NOT dir_name IN_LIST HILS_TEST_DIRS)
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Style: every tracked C++ source is clang-formatted (.clang-format); CI runs it with the rest.
if(NOT HILS_TEST_DIRS)
  add_test(NAME style_clang_format COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_format.sh)
  set_tests_properties(style_clang_format PROPERTIES SKIP_RETURN_CODE 77 LABELS style)
endif()
