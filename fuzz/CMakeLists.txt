# libFuzzer targets (HILS_FUZZ=ON, clang): one executable per fuzz/<name>_fuzz.cc, linked with
# -fsanitize=fuzzer against the project's libraries (built with fuzzer-no-link, ASan, UBSan).
# Seed corpora: fuzz/corpus/<name>/; dictionaries: fuzz/<name>.dict. Run: scripts/fuzz.sh.
file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
add_custom_target(hils_fuzz)
foreach(src ${FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(name MATCHES "^st_")
    target_link_libraries(${name} PRIVATE plc_emulator hils_config)
  else()
    target_link_libraries(${name} PRIVATE sim gateway hils_config)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(hils_fuzz ${name})
endforeach()
