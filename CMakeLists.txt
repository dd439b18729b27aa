cmake_minimum_required(VERSION 3.20)
project(tglang_studio LANGUAGES CXX)

# Native:      cmake -S . -B build/native && cmake --build build/native -j2
# WebAssembly: NODE_PATH=/usr/share/nodejs emcmake cmake -S . -B build/wasm && cmake --build build/wasm -j2
# Fuzzing:     cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DTG_FUZZ=ON
# (scripts/build.sh and scripts/test.sh do all of this.)

option(TG_FUZZ "Build the libFuzzer targets (clang++ only; sanitized tgcore, no CLI/tests)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(TG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TG_FUZZ=ON needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # Asserts stay on (no NDEBUG) whatever the build type. Set before any target exists, so
  # every layer is instrumented (coverage for libFuzzer, ASan).
  foreach(_cfg DEBUG RELEASE RELWITHDEBINFO MINSIZEREL)
    set(CMAKE_CXX_FLAGS_${_cfg} "-O1 -gline-tables-only")
  endforeach()
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

# ---------------------------------------------------------------- layers
# core/ is one static library per component (docs/architecture.md draws the graph). Each
# layer sees only the headers of the layers it may use: its include path is a folder of
# symlinks (build/<tree>/layers/<layer>/) holding itself and its dependencies, transitively,
# so a back-edge (say vm/ including lang/) fails to compile instead of growing silently.
# tg_layer(NAME [DEPS ...]): target tg_NAME from core/NAME/*.cpp (INTERFACE if none yet).
add_library(tg_config INTERFACE)  # flags every layer shares (targets, threads)
# Eigen's SIMD paths sum in a different order natively (SSE/AVX) than in the wasm build
# (scalar): its results must be the same bits on every target.
target_compile_definitions(tg_config INTERFACE EIGEN_DONT_VECTORIZE)
set(TG_LAYER_ROOT "${CMAKE_CURRENT_BINARY_DIR}/layers")
# tg_layer_includes(TARGET NAME DEPS...): TARGET compiles with the headers of NAME and the
# closure of DEPS (each dep must be a layer declared before).
function(tg_layer_includes target name)
  set(_closure ${name})
  foreach(_d ${ARGN})
    list(APPEND _closure ${_d} ${TG_LAYER_CLOSURE_${_d}})
  endforeach()
  list(REMOVE_DUPLICATES _closure)
  set(TG_LAYER_CLOSURE_${name} ${_closure} PARENT_SCOPE)
  set(_inc "${TG_LAYER_ROOT}/${name}")
  file(MAKE_DIRECTORY "${_inc}")
  foreach(_d ${_closure})
    if(NOT EXISTS "${_inc}/${_d}")
      file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}/core/${_d}" "${_inc}/${_d}" SYMBOLIC)
    endif()
  endforeach()
  if(target)
    target_include_directories(${target} PRIVATE "${_inc}")
  endif()
  file(APPEND "${CMAKE_CURRENT_BINARY_DIR}/layers.txt" "${name}: ${ARGN}\n")
endfunction()

function(tg_layer name)
  cmake_parse_arguments(L "" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/${name}/*.cpp")
  set(_deps "")
  foreach(_d ${L_DEPS})
    list(APPEND _deps tg_${_d})
  endforeach()
  if(_src)
    add_library(tg_${name} STATIC ${_src})
    target_link_libraries(tg_${name} PUBLIC tg_config ${_deps})
    tg_layer_includes(tg_${name} ${name} ${L_DEPS})
  else()
    add_library(tg_${name} INTERFACE)
    target_link_libraries(tg_${name} INTERFACE tg_config ${_deps})
    tg_layer_includes("" ${name} ${L_DEPS})
  endif()
  set(TG_LAYER_CLOSURE_${name} ${TG_LAYER_CLOSURE_${name}} PARENT_SCOPE)
endfunction()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/layers.txt" "")

# OpenMesh Core (mesh connectivity and properties; no OpenMesh IO), compiled from the
# Debian source package that scripts/deps.sh unpacks, for both targets (see that script).
set(TG_OPENMESH_DIR "${CMAKE_CURRENT_SOURCE_DIR}/build/deps/openmesh" CACHE PATH "OpenMesh source tree")
set(_om "${TG_OPENMESH_DIR}/src/OpenMesh/Core")
if(NOT EXISTS "${_om}/Mesh/PolyConnectivity.cc")
  message(FATAL_ERROR "OpenMesh source not found in ${TG_OPENMESH_DIR}: run bash scripts/setup.sh (or scripts/deps.sh)")
endif()
add_library(tg_openmesh STATIC
  ${_om}/Mesh/ArrayKernel.cc ${_om}/Mesh/BaseKernel.cc ${_om}/Mesh/PolyConnectivity.cc
  ${_om}/Mesh/TriConnectivity.cc ${_om}/Utils/BaseProperty.cc ${_om}/Utils/Endian.cc
  ${_om}/Utils/PropertyCreator.cc ${_om}/Utils/RandomNumberGenerator.cc ${_om}/System/omstream.cc)
target_include_directories(tg_openmesh SYSTEM PUBLIC "${TG_OPENMESH_DIR}/src")
target_compile_definitions(tg_openmesh PUBLIC _USE_MATH_DEFINES)
target_compile_options(tg_openmesh PRIVATE -w)
target_link_libraries(tg_openmesh PRIVATE tg_config)  # the same target flags (wasm: -fwasm-exceptions)
set_target_properties(tg_openmesh PROPERTIES POSITION_INDEPENDENT_CODE ON)

tg_layer(util)
tg_layer(vis DEPS util)                     # .tgvis scene files: plain C++, nothing of the VM
tg_layer(types DEPS util)                   # static types: checker, type descriptors, VM checks
tg_layer(lang DEPS util types)              # lexer, parser, AST, checker
tg_layer(bytecode DEPS util)                # opcode table, Program, .tgb (CBOR), verifier, disasm
tg_layer(compiler DEPS lang bytecode)       # typed AST -> Program
tg_layer(object DEPS util)                  # values, heap objects, errors, printing, equality
tg_layer(runtime DEPS object)               # registry, native interface, array kernels, sin/cos
tg_layer(geom DEPS util)                    # geometry kernels: plain C++, nothing of the VM
target_link_libraries(tg_geom PUBLIC tg_openmesh)
tg_layer(vm DEPS bytecode object runtime types)  # linking and running a Program
tg_layer(stdlib DEPS runtime geom vis)      # library modules and types (bindings)
tg_layer(api DEPS compiler vm stdlib)       # the embedding API: build, run, test, REPL
# Everything (for tests, fuzzers and tools, which may see every layer).
add_library(tgcore INTERFACE)
target_link_libraries(tgcore INTERFACE tg_api)
target_include_directories(tgcore INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/core")
file(GLOB TG_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/cli/*.cpp")

# ---------------------------------------------------------------- dependencies
if(EMSCRIPTEN)
  # Never put /usr/include on em++'s include path (it clashes with the Emscripten
  # sysroot): expose the header-only libraries through a folder of symlinks instead.
  set(TG_SYSDEPS "${CMAKE_CURRENT_BINARY_DIR}/sysdeps")
  file(MAKE_DIRECTORY "${TG_SYSDEPS}")
  foreach(_dep
      "Eigen=/usr/include/eigen3/Eigen"
      "unsupported=/usr/include/eigen3/unsupported"
      "nlohmann=/usr/include/nlohmann"
      "nanoflann.hpp=/usr/include/nanoflann.hpp"
      "boost=/usr/include/boost"
      "CGAL=/usr/include/CGAL")
    string(REPLACE "=" ";" _pair "${_dep}")
    list(GET _pair 0 _name)
    list(GET _pair 1 _target)
    if(EXISTS "${_target}" AND NOT EXISTS "${TG_SYSDEPS}/${_name}")
      file(CREATE_LINK "${_target}" "${TG_SYSDEPS}/${_name}" SYMBOLIC)
    endif()
  endforeach()
  if(NOT EXISTS "${TG_SYSDEPS}/Eigen")
    message(WARNING "Eigen not found at /usr/include/eigen3 (apt-get install libeigen3-dev)")
  endif()
  target_include_directories(tg_config SYSTEM INTERFACE "${TG_SYSDEPS}")
  target_compile_definitions(tg_config INTERFACE TG_WASM=1 TG_HAVE_THREADS=0)
  # -mbulk-memory: memset/memcpy as single memory.fill/memory.copy instructions (every
  # current engine has them); without it the VM stack's 16 MiB calloc runs as a byte loop
  # in baseline-compiled code, about 0.2 s of every start-up.
  target_compile_options(tg_config INTERFACE -fwasm-exceptions -mbulk-memory)
  target_link_options(tg_config INTERFACE -mbulk-memory)
  # SIMD128 only where the code is written for it (sin/cos: two lanes); elsewhere clang's
  # auto-vectorised loops ran slower under V8 than the scalar ones.
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/core/util/trig.cpp"
    PROPERTIES COMPILE_OPTIONS -msimd128)
else()
  find_package(Eigen3 3.3 NO_MODULE QUIET)
  if(TARGET Eigen3::Eigen)
    target_link_libraries(tg_config INTERFACE Eigen3::Eigen)
  elseif(EXISTS /usr/include/eigen3)
    target_include_directories(tg_config SYSTEM INTERFACE /usr/include/eigen3)
  else()
    message(WARNING "Eigen3 not found (apt-get install libeigen3-dev)")
  endif()
  set(THREADS_PREFER_PTHREAD_FLAG ON)
  find_package(Threads REQUIRED)
  target_link_libraries(tg_config INTERFACE Threads::Threads)
  # One section per function, so the CLI can be linked in cmake/tglang.order (below)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(tg_config INTERFACE -ffunction-sections)
  endif()
  target_compile_definitions(tg_config INTERFACE TG_HAVE_THREADS=1)
endif()
# trig.cpp's vector lanes take square roots that are never of negatives: without errno
# to set, sqrt is one instruction per lane instead of a call guard (atan2's array form 2x).
set_property(SOURCE "${CMAKE_CURRENT_SOURCE_DIR}/core/util/trig.cpp" APPEND PROPERTY COMPILE_OPTIONS -fno-math-errno)

# ---------------------------------------------------------------- fuzzing build
if(TG_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

# ---------------------------------------------------------------- CLI
if(TG_CLI_SOURCES)
  add_executable(tglang ${TG_CLI_SOURCES})
  tg_layer_includes(tglang cli api)
  target_link_libraries(tglang PRIVATE tg_api)
  set_target_properties(tglang PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  if(EMSCRIPTEN)
    # build/wasm/tglang.js + tglang.wasm; `node build/wasm/tglang.js run f.tg` acts like
    # the native CLI. NODERAWFS: the real file system, relative to the process cwd.
    # WASM_ASYNC_COMPILATION=0: the loader reads tglang.wasm with fs.readFileSync
    # instead of trying fetch() (which Node 20 has and which fails on a file path).
    # The pre-js re-runs node with a larger --stack-size (see the file).
    set_target_properties(tglang PROPERTIES SUFFIX ".js")
    target_link_options(tglang PRIVATE
      -fwasm-exceptions
      -sNODERAWFS=1
      -sENVIRONMENT=node
      -sALLOW_MEMORY_GROWTH=1
      -sTOTAL_STACK=8MB          # called STACK_SIZE from Emscripten 3.1.25 on
      -sEXIT_RUNTIME=1
      -sWASM_ASYNC_COMPILATION=0
      "--pre-js=${CMAKE_CURRENT_SOURCE_DIR}/cmake/node_stack_prejs.js")
    set_property(TARGET tglang APPEND PROPERTY LINK_DEPENDS
      "${CMAKE_CURRENT_SOURCE_DIR}/cmake/node_stack_prejs.js")
  else()
    target_link_libraries(tglang PRIVATE Threads::Threads)
    # A static executable: no dynamic loader, no libc/libm to map and relocate, no symbol
    # lookups, no relocated pages to copy. `tglang run` of `print(1);` took 0.7-1.3 ms less
    # than linked against the shared libc (bench/RESULTS.md, 2026-12-18; its floor on this
    # machine, an empty static C program, is about 2 ms). Not position-independent (a
    # static-pie relocates itself: 15 more page faults, 0.4 ms), so the executable's own
    # code and data are not randomised (the heap, stack and mappings still are).
    # TG_STATIC_CLI=OFF, or a toolchain without static libraries: only libstdc++ and
    # libgcc linked in (resolving libstdc++'s few thousand symbols at every start cost a
    # third of a one-line script's instructions).
    option(TG_STATIC_CLI "Link the tglang executable statically (faster start-up)" ON)
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
      if(TG_STATIC_CLI)
        include(CheckCXXSourceCompiles)
        set(CMAKE_REQUIRED_LINK_OPTIONS -static)
        set(CMAKE_REQUIRED_LIBRARIES Threads::Threads)
        check_cxx_source_compiles(
          "#include <cmath>\n#include <thread>\nint main(int c, char**) { double r = 0; std::thread t([&] { r = std::sin(c); }); t.join(); return r > 2; }"
          TG_CAN_LINK_STATIC)
        unset(CMAKE_REQUIRED_LINK_OPTIONS)
        unset(CMAKE_REQUIRED_LIBRARIES)
      endif()
      if(TG_STATIC_CLI AND TG_CAN_LINK_STATIC)
        target_link_options(tglang PRIVATE -static)
      else()
        target_link_options(tglang PRIVATE -static-libstdc++ -static-libgcc)
      endif()
      # The functions a short script runs, first and together (cmake/tglang.order, made by
      # scripts/startup_order.sh): start-up then faults in a few 64 KiB windows of code
      # instead of 38 of the 56 (a fault costs 10-20 us on the benchmark machine). Needs
      # lld for --symbol-ordering-file; without it the order is the linker's own.
      set(TG_CLI_ORDER "${CMAKE_CURRENT_SOURCE_DIR}/cmake/tglang.order")
      if(EXISTS "${TG_CLI_ORDER}")
        include(CheckCXXSourceCompiles)
        set(CMAKE_REQUIRED_LINK_OPTIONS -fuse-ld=lld)
        check_cxx_source_compiles("int main() { return 0; }" TG_HAVE_LLD)
        unset(CMAKE_REQUIRED_LINK_OPTIONS)
        if(TG_HAVE_LLD)
          target_link_options(tglang PRIVATE -fuse-ld=lld "LINKER:--symbol-ordering-file=${TG_CLI_ORDER}"
                              "LINKER:--no-warn-symbol-ordering")
          set_property(TARGET tglang APPEND PROPERTY LINK_DEPENDS "${TG_CLI_ORDER}")
        endif()
      endif()
    endif()
  endif()
else()
  message(WARNING "core/cli/ has no .cpp files yet: the tglang executable is not built")
endif()

# ---------------------------------------------------------------- the Studio's wasm engine
if(EMSCRIPTEN)
  add_subdirectory(wasm)
endif()

# ---------------------------------------------------------------- tests
if(NOT EMSCRIPTEN)
  enable_testing()
  add_subdirectory(tests)
endif()
