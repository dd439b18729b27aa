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

# ---------------------------------------------------------------- sources
file(GLOB_RECURSE TG_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp")
file(GLOB_RECURSE TG_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/cli/*.cpp")
if(TG_CLI_SOURCES)
  list(REMOVE_ITEM TG_CORE_SOURCES ${TG_CLI_SOURCES})
endif()
if(NOT TG_CORE_SOURCES)
  # Keeps the build configurable before the first core source exists.
  set(_tg_stub "${CMAKE_CURRENT_BINARY_DIR}/tgcore_empty.cpp")
  file(WRITE "${_tg_stub}" "// generated: core/ has no .cpp files yet\n")
  set(TG_CORE_SOURCES "${_tg_stub}")
endif()

if(TG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TG_FUZZ=ON needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # Asserts stay on (no NDEBUG) whatever the build type.
  foreach(_cfg DEBUG RELEASE RELWITHDEBINFO MINSIZEREL)
    set(CMAKE_CXX_FLAGS_${_cfg} "-O1 -gline-tables-only")
  endforeach()
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

add_library(tgcore STATIC ${TG_CORE_SOURCES})
target_include_directories(tgcore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/core")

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
  target_include_directories(tgcore SYSTEM PUBLIC "${TG_SYSDEPS}")
  target_compile_definitions(tgcore PUBLIC TG_WASM=1 TG_HAVE_THREADS=0)
  # -mbulk-memory: memset/memcpy as single memory.fill/memory.copy instructions (every
  # current engine has them); without it the VM stack's 16 MiB calloc runs as a byte loop
  # in baseline-compiled code, about 0.2 s of every start-up.
  target_compile_options(tgcore PUBLIC -fwasm-exceptions -mbulk-memory)
  target_link_options(tgcore PUBLIC -mbulk-memory)
  # SIMD128 only where the code is written for it (sin/cos: two lanes); elsewhere clang's
  # auto-vectorised loops ran slower under V8 than the scalar ones.
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/core/runtime/trig.cpp"
    PROPERTIES COMPILE_OPTIONS -msimd128)
else()
  find_package(Eigen3 3.3 NO_MODULE QUIET)
  if(TARGET Eigen3::Eigen)
    target_link_libraries(tgcore PUBLIC Eigen3::Eigen)
  elseif(EXISTS /usr/include/eigen3)
    target_include_directories(tgcore SYSTEM PUBLIC /usr/include/eigen3)
  else()
    message(WARNING "Eigen3 not found (apt-get install libeigen3-dev)")
  endif()
  set(THREADS_PREFER_PTHREAD_FLAG ON)
  find_package(Threads REQUIRED)
  target_link_libraries(tgcore PUBLIC Threads::Threads)
  target_compile_definitions(tgcore PUBLIC TG_HAVE_THREADS=1)
endif()

# ---------------------------------------------------------------- fuzzing build
if(TG_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

# ---------------------------------------------------------------- CLI
if(TG_CLI_SOURCES)
  add_executable(tglang ${TG_CLI_SOURCES})
  target_link_libraries(tglang PRIVATE tgcore)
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
    # libstdc++ linked in: resolving its few thousand symbols at every start cost a third
    # of `tglang run` on a one-line script (1.7M of 4.9M instructions, callgrind)
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
      target_link_options(tglang PRIVATE -static-libstdc++ -static-libgcc)
    endif()
  endif()
else()
  message(WARNING "core/cli/ has no .cpp files yet: the tglang executable is not built")
endif()

# ---------------------------------------------------------------- tests
if(NOT EMSCRIPTEN)
  enable_testing()
  add_subdirectory(tests)
endif()
