// --pre-js of the Node CLI build (build/wasm/tglang.js). Wasm frames run on V8's native
// stack, which Node limits to ~1 MB (about 10k small C++ frames), far below the native
// CLI's 8 MB. Re-run this script once under `node --stack-size=...` so deep recursion
// behaves as natively. TG_NODE_STACK_KB sets the size (default 4000; 0 disables). It must
// stay below the OS thread stack (`ulimit -s`, normally 8192) or Node segfaults.
(function () {
  if (typeof process !== "object" || !process.versions || !process.versions.node) return;
  var kb = process.env.TG_NODE_STACK_KB === undefined ? 4000 : Number(process.env.TG_NODE_STACK_KB);
  if (!(kb > 0) || process.env.TG_NODE_REEXEC === "1" ||
      process.execArgv.some(function (a) { return a.indexOf("--stack-size") === 0; })) return;
  var env = Object.assign({}, process.env, { TG_NODE_REEXEC: "1" });
  var r = require("child_process").spawnSync(process.execPath,
      ["--stack-size=" + kb].concat(process.execArgv, [process.argv[1]], process.argv.slice(2)),
      { stdio: "inherit", env: env });
  if (r.error) throw r.error;
  if (r.signal) process.kill(process.pid, r.signal);
  process.exit(r.status === null ? 1 : r.status);
})();
