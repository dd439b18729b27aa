// Runs inside the module factory, before Emscripten's environment set-up. Under Node an ES
// module has no `require` or `__dirname`, which Emscripten 3.1.6's Node branch uses (a
// newer Emscripten makes them itself): wasm/engine.mjs passes them in. In a browser or
// worker both stay undefined and are never read.
var require = Module['nodeRequire'];
var __dirname = Module['nodeDirname'];
