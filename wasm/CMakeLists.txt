# The Studio's engine: build/wasm/tglang_engine.mjs + tglang_engine.wasm, an ES module
# factory for a browser Web Worker (and Node), with an in-memory file system (MEMFS).
# wasm/engine.mjs wraps it (wasm/README.md). Only in the Emscripten build.
add_executable(tglang_engine engine_bindings.cpp)
# the bindings see what the embedding API sees (core/api and the layers below it)
target_include_directories(tglang_engine PRIVATE "${TG_LAYER_ROOT}/api")
target_link_libraries(tglang_engine PRIVATE tg_api)
# .mjs: Node loads it as an ES module (a .js file next to the CommonJS tglang.js would not)
set_target_properties(tglang_engine PROPERTIES SUFFIX ".mjs"
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
set(TG_ENGINE_OPT "-O2" CACHE STRING "Link-time optimisation level of the engine (wasm-opt)")
target_link_options(tglang_engine PRIVATE
  ${TG_ENGINE_OPT}
  -fwasm-exceptions
  -sMODULARIZE=1
  -sEXPORT_ES6=1
  -sEXPORT_NAME=createTglangEngineModule
  -sENVIRONMENT=web,worker,node
  -sALLOW_MEMORY_GROWTH=1
  # engine.mjs makes the memory, so the page chooses the cap (maxMemoryMB) up to this
  -sIMPORTED_MEMORY=1
  -sMAXIMUM_MEMORY=2GB
  -sTOTAL_STACK=8MB           # the C stack, as the CLI's (STACK_SIZE from 3.1.25 on)
  # a library must not install process-wide handlers (3.1.6 adds them under Node)
  -sNODEJS_CATCH_EXIT=0
  -sNODEJS_CATCH_REJECTION=0
  -sEXPORTED_RUNTIME_METHODS=FS,ccall,UTF8ToString
  "--pre-js=${CMAKE_CURRENT_SOURCE_DIR}/engine_prejs.js")
set_property(TARGET tglang_engine APPEND PROPERTY LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/engine_prejs.js")
