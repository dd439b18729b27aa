# libFuzzer targets; only used when configured with -DTG_FUZZ=ON and clang++:
#   cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DTG_FUZZ=ON
#   cmake --build build/fuzz -j2 --target fuzz_frontend
#   build/fuzz/fuzz_frontend -max_total_time=60 -dict=tests/fuzz/fuzz_frontend.dict CORPUS_DIR
# The top level compiles tgcore with -fsanitize=fuzzer-no-link,address (asserts on).
# Every tests/fuzz/fuzz_<name>.cpp becomes the target fuzz_<name> (build/fuzz/fuzz_<name>);
# an optional fuzz_<name>.dict beside it is passed as -dict by scripts/test.sh.
# A target of the geometry layer alone (TG_FUZZ_GEOM) links tg_geom, not tgcore, and sees only
# geom/'s headers and util/'s, like the layer itself.
# Seeds: scripts/test.sh copies tests/fuzz/corpus/<target>/ into the corpus before a run.
file(GLOB TG_FUZZ_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp")
set(TG_FUZZ_GEOM fuzz_mesh_io fuzz_volume_io)
set(TG_FUZZ_TARGETS "")
foreach(_src ${TG_FUZZ_SOURCES})
  get_filename_component(_name "${_src}" NAME_WE)
  if(_name STREQUAL "fuzz_frontend" AND NOT EXISTS "${CMAKE_SOURCE_DIR}/core/api/frontend_check.h")
    message(WARNING "core/api/frontend_check.h does not exist yet: fuzz_frontend not built")
    continue()
  endif()
  add_executable(${_name} "${_src}")
  if(_name IN_LIST TG_FUZZ_GEOM)
    target_link_libraries(${_name} PRIVATE tg_geom)
    target_include_directories(${_name} PRIVATE "${TG_LAYER_ROOT}/geom")
  else()
    target_link_libraries(${_name} PRIVATE tgcore)
  endif()
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer,address)
  set_target_properties(${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
  list(APPEND TG_FUZZ_TARGETS ${_name})
endforeach()
# scripts/test.sh reads this list to know which targets to build and run.
file(WRITE "${CMAKE_BINARY_DIR}/fuzz_targets.txt" "")
foreach(_t ${TG_FUZZ_TARGETS})
  file(APPEND "${CMAKE_BINARY_DIR}/fuzz_targets.txt" "${_t}\n")
endforeach()
message(STATUS "fuzz targets: ${TG_FUZZ_TARGETS}")
