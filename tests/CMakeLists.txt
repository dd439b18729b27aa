# Test registration (native builds only). Run: ctest --test-dir build/native --output-on-failure -j2
# Prefer the system interpreter: a pyenv shim costs ~0.3 s of start-up per test.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(TG_DRIVER "${CMAKE_CURRENT_SOURCE_DIR}/run_tg_test.py")

# ---------------------------------------------------------------- (a) unit tests
file(GLOB TG_UNIT_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp")
if(TG_UNIT_SOURCES)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(tg_unit_tests ${TG_UNIT_SOURCES})
  target_link_libraries(tg_unit_tests PRIVATE tgcore GTest::gtest_main)
  # tests that read the conformance corpus (test_bytecode_safety.cpp)
  target_compile_definitions(tg_unit_tests PRIVATE TG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # PRE_TEST: discovery happens when ctest runs, so a crashing test fails its test
  # instead of the build.
  gtest_discover_tests(tg_unit_tests
    TEST_PREFIX "unit/"
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 60)
else()
  message(STATUS "tests/unit has no .cpp files: no unit tests")
endif()

# ---------------------------------------------------------------- (a2) .tgvis: C++ writer -> JS reader
# tgvis_fixtures writes .tgvis files (and what web/tgvis.js must read from them) into
# build/<tree>/tgvis-fixtures; web/node then runs `node --test web/` (the reader's tests on
# them, and the viewer's pure modules: web/viewer/test/).
add_executable(tgvis_fixtures tgvis_fixtures.cpp)
target_link_libraries(tgvis_fixtures PRIVATE tg_vis)
target_include_directories(tgvis_fixtures PRIVATE "${CMAKE_SOURCE_DIR}/core")
find_program(TG_NODE NAMES node nodejs)
if(TG_NODE)
  set(_tgvis_fixtures "${CMAKE_BINARY_DIR}/tgvis-fixtures")
  add_test(NAME "web/tgvis-fixtures" COMMAND tgvis_fixtures "${_tgvis_fixtures}")
  set_tests_properties("web/tgvis-fixtures" PROPERTIES FIXTURES_SETUP tgvis_files TIMEOUT 60 LABELS web)
  add_test(NAME "web/node" COMMAND "${TG_NODE}" --test "${CMAKE_SOURCE_DIR}/web/"
           WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
  set_tests_properties("web/node" PROPERTIES FIXTURES_REQUIRED tgvis_files TIMEOUT 120 LABELS web
                       ENVIRONMENT "TGVIS_FIXTURES=${_tgvis_fixtures}")
else()
  message(STATUS "node not found: web/ tests (web/node) not registered")
endif()

if(NOT TARGET tglang)
  message(STATUS "no tglang target: conformance and listing tests not registered")
  return()
endif()

# ---------------------------------------------------------------- (b) conformance
file(GLOB_RECURSE TG_CONFORMANCE CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/conformance/*.tg")
foreach(_tg ${TG_CONFORMANCE})
  file(RELATIVE_PATH _rel "${CMAKE_CURRENT_SOURCE_DIR}/conformance" "${_tg}")
  add_test(NAME "conf/${_rel}"
           COMMAND Python3::Interpreter "${TG_DRIVER}" --exe "$<TARGET_FILE:tglang>" "${_tg}")
  set_tests_properties("conf/${_rel}" PROPERTIES TIMEOUT 70 SKIP_RETURN_CODE 77 LABELS conformance)
endforeach()
list(LENGTH TG_CONFORMANCE _n)
message(STATUS "conformance tests: ${_n}")

# The whole corpus again through .tgb files (compile, then run the bytecode): a .tgb must
# behave exactly like its source.
add_test(NAME "conf-tgb/all"
         COMMAND Python3::Interpreter "${TG_DRIVER}" --exe "$<TARGET_FILE:tglang>" --via-tgb -j 2
                 --all "${CMAKE_CURRENT_SOURCE_DIR}/conformance")
set_tests_properties("conf-tgb/all" PROPERTIES TIMEOUT 600 LABELS conformance)
# parfor and parallel:: must print the same for any thread count.
foreach(_t 1 3)
  add_test(NAME "conf-threads${_t}/parallel"
           COMMAND Python3::Interpreter "${TG_DRIVER}" --exe "$<TARGET_FILE:tglang>" -j 2
                   --all "${CMAKE_CURRENT_SOURCE_DIR}/conformance/parfor")
  set_tests_properties("conf-threads${_t}/parallel" PROPERTIES TIMEOUT 300 LABELS conformance
                       ENVIRONMENT "TG_THREADS=${_t}")
endforeach()

# ---------------------------------------------------------------- (c) thesis listings
# Listings live read-only in ../shared/seed/listings. A listing with an expectation file
# tests/listings/<name>.out is run (driver run mode, stdout compared to that file;
# optional tests/listings/<name>.args holds driver directives such as `mode: test`,
# `args: ...`, `expect-exit: N`, `expect-stderr: ...`, one per line). Every other listing
# must pass `tglang check` (exit 0, or exit 2 with only "is not available" diagnostics).
# Listings run in build/native/listing-work/<name>/ so the files they save stay there.
get_filename_component(TG_LISTINGS "${CMAKE_SOURCE_DIR}/../shared/seed/listings" ABSOLUTE)
if(EXISTS "${TG_LISTINGS}")
  file(GLOB TG_LISTING_FILES CONFIGURE_DEPENDS "${TG_LISTINGS}/*.tg")
  file(GLOB _expectations CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/listings/*")
  set(_nrun 0)
  set(_ncheck 0)
  foreach(_tg ${TG_LISTING_FILES})
    get_filename_component(_name "${_tg}" NAME_WE)
    set(_exp "${CMAKE_CURRENT_SOURCE_DIR}/listings/${_name}.out")
    set(_args "${CMAKE_CURRENT_SOURCE_DIR}/listings/${_name}.args")
    # A fragment runs inside a program of ours: NAME.prelude.tg + the listing + NAME.epilogue.tg
    set(_wrap "")
    foreach(_part prelude epilogue)
      if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/listings/${_name}.${_part}.tg")
        list(APPEND _wrap --${_part} "${CMAKE_CURRENT_SOURCE_DIR}/listings/${_name}.${_part}.tg")
      endif()
    endforeach()
    set(_work "${CMAKE_BINARY_DIR}/listing-work/${_name}")
    if(EXISTS "${_exp}" OR EXISTS "${_args}")
      set(_extra "")
      if(EXISTS "${_args}")
        set(_extra --directives "${_args}")
      endif()
      add_test(NAME "listing/${_name}"
               COMMAND Python3::Interpreter "${TG_DRIVER}" --exe "$<TARGET_FILE:tglang>"
                       --expected "${_exp}" --cwd "${_work}" ${_extra} ${_wrap} "${_tg}")
      # (an absent .out means: empty stdout, unless the .args file gives expect-stdout-re)
      math(EXPR _nrun "${_nrun} + 1")
    else()
      add_test(NAME "listing/${_name}"
               COMMAND Python3::Interpreter "${TG_DRIVER}" --exe "$<TARGET_FILE:tglang>"
                       --check-listing --check-rules "${CMAKE_CURRENT_SOURCE_DIR}/listings/${_name}.check"
                       --cwd "${_work}" "${_tg}")
      math(EXPR _ncheck "${_ncheck} + 1")
    endif()
    set_tests_properties("listing/${_name}" PROPERTIES TIMEOUT 70 SKIP_RETURN_CODE 77 LABELS listing)
  endforeach()
  message(STATUS "listing tests: ${_nrun} run with expected output, ${_ncheck} check-only")
else()
  message(STATUS "SKIP listing tests: ${TG_LISTINGS} not found (no ../shared checkout)")
endif()

# ---------------------------------------------------------------- (d) command line
add_test(NAME "cli/all"
         COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py" --exe "$<TARGET_FILE:tglang>")
set_tests_properties("cli/all" PROPERTIES TIMEOUT 120 LABELS cli)

# ---------------------------------------------------------------- (e) examples
# Every examples/NAME.tg with an expected NAME.out runs like a conformance test.
file(GLOB TG_EXAMPLES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/examples/*.tg")
foreach(_tg ${TG_EXAMPLES})
  get_filename_component(_name "${_tg}" NAME_WE)
  if(EXISTS "${CMAKE_SOURCE_DIR}/examples/${_name}.out")
    add_test(NAME "example/${_name}"
             COMMAND Python3::Interpreter "${TG_DRIVER}" --exe "$<TARGET_FILE:tglang>" "${_tg}")
    set_tests_properties("example/${_name}" PROPERTIES TIMEOUT 120 LABELS example)
  endif()
endforeach()

# ---------------------------------------------------------------- layer graph
# core/'s layers include only what they may use (docs/architecture.md, "Layers").
add_test(NAME "layers/graph"
         COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py"
                 --build "${CMAKE_BINARY_DIR}" --source "${CMAKE_SOURCE_DIR}" --cxx "${CMAKE_CXX_COMPILER}")
set_tests_properties("layers/graph" PROPERTIES TIMEOUT 120)

# ---------------------------------------------------------------- (e) hostile bytecode
# Hand-made .tgb files (stack underflow/overflow, bad jumps, wrong operand kinds, truncated
# sections, huge counts): each must exit 2 with "invalid bytecode: ..." naming the defect.
add_test(NAME "bytecode/hostile"
         COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/bytecode/hostile.py"
                 --exe "$<TARGET_FILE:tglang>" --out "${CMAKE_BINARY_DIR}/hostile-tgb")
set_tests_properties("bytecode/hostile" PROPERTIES TIMEOUT 300)
