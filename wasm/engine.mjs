// tgLang engine for the Studio's Web Worker (and Node): the compiler and VM in WebAssembly
// (build/wasm/tglang_engine.{mjs,wasm}) behind a small promise API. wasm/README.md
// documents it; wasm/test/ exercises every call.
//
//   import { createEngine } from './engine.mjs';
//   const engine = await createEngine();
//   engine.writeFile('main.tg', 'print("hi");');
//   const r = await engine.run('main.tg', [], { onStdout: (s) => term.write(s) });
//
// One engine runs one thing at a time (a run or a REPL input); a second call while one is
// running is refused. Programs run in slices of VM ticks with a yield to the event loop
// between slices, so the worker still receives messages (Stop) while a program runs.

const PROJECT = '/project';  // the virtual project folder; relative paths start here
const WASM_PAGE = 65536;
const DEFAULT_MAX_MEMORY_MB = 1024;  // the browser tab also holds the UI and the viewer
const LIMIT_MAX_MEMORY_MB = 2048;    // the module's own maximum (-sMAXIMUM_MEMORY)
const INITIAL_MEMORY_MB = 16;        // the module's declared minimum (-sINITIAL_MEMORY)
const DEFAULT_SLICE_MS = 10;
const MIN_BUDGET = 4096;             // the VM counts ticks 4096 at a time
const MAX_BUDGET = 1 << 24;          // ~60 ms of the fastest loop (an empty `while true`)

const isNode = typeof process === 'object' && typeof process.versions?.node === 'string' &&
  typeof window === 'undefined' && typeof importScripts !== 'function';

const now = () => (typeof performance !== 'undefined' ? performance.now() : Date.now());

// A macrotask boundary without setTimeout's clamping (4 ms once nested in browsers):
// pending messages (a Stop) are delivered before the next slice runs.
function makeYield() {
  if (typeof setImmediate === 'function') return () => new Promise((resolve) => setImmediate(resolve));
  const channel = new MessageChannel();
  const waiting = [];
  channel.port1.onmessage = () => waiting.shift()();
  return () => new Promise((resolve) => {
    waiting.push(resolve);
    channel.port2.postMessage(0);
  });
}

// Absolute, normalised path in the virtual FS ('a/../b' -> '/project/b').
function resolvePath(path) {
  if (typeof path !== 'string' || path === '') throw new TypeError('a path must be a non-empty string');
  const parts = [];
  for (const p of (path.startsWith('/') ? path : `${PROJECT}/${path}`).split('/')) {
    if (p === '' || p === '.') continue;
    if (p === '..') parts.pop();
    else parts.push(p);
  }
  return '/' + parts.join('/');
}

// A path as the programs and diagnostics see it: relative to the project when inside it.
function projectRelative(abs) {
  return abs.startsWith(PROJECT + '/') ? abs.slice(PROJECT.length + 1) : abs;
}

export class EngineError extends Error {}

// options: {
//   locateFile(path, scriptDirectory)  where the .wasm is (default: next to tglang_engine.mjs)
//   moduleUrl     URL of tglang_engine.mjs (default ../build/wasm/tglang_engine.mjs)
//   wasmBinary    the .wasm bytes, if the host has them already (Node reads the file itself)
//   maxMemoryMB   heap cap, 32..2048 (default 1024): past it an allocation is the program's
//                 "out of memory" tgRuntimeError, not a crashed tab
// }
export async function createEngine(options = {}) {
  const maxMemoryMB = options.maxMemoryMB ?? DEFAULT_MAX_MEMORY_MB;
  if (!Number.isInteger(maxMemoryMB) || maxMemoryMB < 32 || maxMemoryMB > LIMIT_MAX_MEMORY_MB)
    throw new RangeError(`maxMemoryMB must be an integer in 32..${LIMIT_MAX_MEMORY_MB}, got ${maxMemoryMB}`);
  const moduleUrl = options.moduleUrl ?? new URL('../build/wasm/tglang_engine.mjs', import.meta.url).href;
  const { default: factory } = await import(moduleUrl);
  const pagesPerMB = (1 << 20) / WASM_PAGE;  // (2048 << 20 overflows an int32)
  const memory = new WebAssembly.Memory({ initial: INITIAL_MEMORY_MB * pagesPerMB, maximum: maxMemoryMB * pagesPerMB });
  let printTarget = null;  // C stdio (not the VM's streams) goes to the running call's stderr
  const moduleArgs = {
    wasmMemory: memory,
    print: (s) => printTarget?.(s + '\n'),
    printErr: (s) => printTarget?.(s + '\n'),
  };
  if (options.locateFile) moduleArgs.locateFile = options.locateFile;
  if (options.wasmBinary) moduleArgs.wasmBinary = options.wasmBinary;
  if (isNode) {
    // Emscripten 3.1.6's Node code wants CommonJS's require and __dirname (wasm/engine_prejs.js).
    const { createRequire } = await import('node:module');
    const { fileURLToPath } = await import('node:url');
    const path = await import('node:path');
    const file = fileURLToPath(moduleUrl);
    moduleArgs.nodeRequire = createRequire(file);
    moduleArgs.nodeDirname = path.dirname(file);
    // Node's fetch cannot read a file path: hand the bytes over (still compiled async).
    if (!moduleArgs.wasmBinary) {
      const { readFile } = await import('node:fs/promises');
      const wasmPath = options.locateFile ? options.locateFile('tglang_engine.wasm', path.dirname(file) + '/')
        : path.join(path.dirname(file), 'tglang_engine.wasm');
      moduleArgs.wasmBinary = await readFile(wasmPath);
    }
  }
  const Module = await factory(moduleArgs);
  return new Engine(Module, memory, (f) => { printTarget = f; });
}

class Engine {
  #M;
  #FS;
  #memory;
  #setPrintTarget;
  #busy = null;         // 'run' | 'repl' while one is in progress
  #stopRequested = false;
  #broken = null;       // set when the wasm instance failed in a way C++ could not catch
  #yield = makeYield();
  #decoder = new TextDecoder('utf-8');

  constructor(Module, memory, setPrintTarget) {
    this.#M = Module;
    this.#FS = Module.FS;
    this.#memory = memory;
    this.#setPrintTarget = setPrintTarget;
    this.#FS.mkdirTree(PROJECT);
    this.#FS.chdir(PROJECT);
  }

  // ---- the virtual project file system (MEMFS; relative paths are under /project)

  // data: a string (written as UTF-8) or bytes (Uint8Array / ArrayBuffer). Makes folders.
  writeFile(path, data) {
    const abs = resolvePath(path);
    const bytes = typeof data === 'string' ? data
      : data instanceof ArrayBuffer ? new Uint8Array(data)
      : ArrayBuffer.isView(data) ? new Uint8Array(data.buffer, data.byteOffset, data.byteLength)
      : null;
    if (bytes === null) throw new TypeError('writeFile: data must be a string, an ArrayBuffer or a typed array');
    const dir = abs.slice(0, abs.lastIndexOf('/'));
    this.#fsCall('writeFile', path, () => {
      if (dir) this.#FS.mkdirTree(dir);
      this.#FS.writeFile(abs, bytes);
    });
  }

  // A copy of the file's bytes (Uint8Array), or its text with { encoding: 'utf8' }.
  readFile(path, { encoding } = {}) {
    const abs = resolvePath(path);
    const bytes = this.#fsCall('readFile', path, () => {
      if (this.#FS.isDir(this.#FS.stat(abs).mode)) throw new EngineError(`readFile: '${path}' is a folder`);
      return this.#FS.readFile(abs);
    });
    if (encoding === 'utf8' || encoding === 'utf-8') return this.#decoder.decode(bytes);
    if (encoding !== undefined) throw new RangeError(`readFile: unknown encoding '${encoding}' (use 'utf8')`);
    return bytes;
  }

  // Every file under dir (default: the whole project), sorted, as paths relative to the
  // project, with sizes: [{ path: 'out/scene.tgvis', size: 1234 }, ...].
  listFiles(dir = '.') {
    const root = resolvePath(dir);
    const files = [];
    const walk = (abs) => {
      for (const name of this.#FS.readdir(abs)) {
        if (name === '.' || name === '..') continue;
        const child = abs === '/' ? `/${name}` : `${abs}/${name}`;
        const st = this.#FS.stat(child);
        if (this.#FS.isDir(st.mode)) walk(child);
        else files.push({ path: projectRelative(child), size: st.size });
      }
    };
    this.#fsCall('listFiles', dir, () => {
      if (!this.#FS.isDir(this.#FS.stat(root).mode)) throw new EngineError(`listFiles: '${dir}' is not a folder`);
      walk(root);
    });
    return files.sort((a, b) => (a.path < b.path ? -1 : a.path > b.path ? 1 : 0));
  }

  removeFile(path) {
    const abs = resolvePath(path);
    this.#fsCall('removeFile', path, () => {
      if (this.#FS.isDir(this.#FS.stat(abs).mode)) throw new EngineError(`removeFile: '${path}' is a folder`);
      this.#FS.unlink(abs);
    });
  }

  // Emscripten's FS throws ErrnoError objects without a message: name the call and path.
  #fsCall(what, path, fn) {
    try {
      return fn();
    } catch (e) {
      if (e instanceof EngineError || !(e && typeof e.errno === 'number')) throw e;
      const reason = { 44: 'no such file or folder', 54: 'not a folder', 31: 'is a folder', 20: 'already exists' }[e.errno]
        ?? `file system error ${e.errno}`;
      throw new EngineError(`${what}: '${path}': ${reason}`);
    }
  }

  // ---- compiling and running

  // `tglang check --json PATH`: [{category, message, file, line, column, endLine, endColumn}]
  // (empty when the program is fine); imports are read from the project.
  check(path) {
    this.#usable();
    return JSON.parse(this.#guard(() => this.#M.ccall('tg_check', 'string', ['string'], [String(path)])));
  }

  // Runs PATH as `tglang run PATH ARGS...` does (top-level statements, then main).
  // options: onStdout(text), onStderr(text): output as it is produced (each slice);
  //   onProgress({elapsedMs, ticks, memoryBytes, heapBytes}): after every slice;
  //   sliceMs (default 10): target time per slice, or sliceBudget: fixed ticks per slice;
  //   interruptFlag: an Int32Array (on a SharedArrayBuffer): when element 0 becomes
  //   non-zero the program stops as by stop(); run() sets it to 0 when it starts;
  //   cwd: the program's working directory (default the project root): relative paths
  //   in the program, PATH and the names in its messages are relative to it.
  // Resolves to {exitCode, error, stopped, diagnostics, ticks, elapsedMs, memoryBytes,
  //   heapBytes}: error is null or {category, message, file, line, column, text} (text as
  //   the CLI prints it, also sent to onStderr); diagnostics are the compile errors
  //   (exit code 2) as check() gives them.
  async run(path, args = [], options = {}) {
    this.#usable();
    if (!Array.isArray(args)) throw new TypeError('run: args must be an array of strings');
    const flag = this.#checkOptions(options);
    const io = this.#outputTo(options);
    const cwd = resolvePath(options.cwd ?? PROJECT);
    this.#fsCall('run', options.cwd ?? '.', () => {
      if (!this.#FS.isDir(this.#FS.stat(cwd).mode)) throw new EngineError(`run: cwd '${options.cwd}' is not a folder`);
    });
    return this.#exclusive('run', async () => {
      this.#FS.chdir(cwd);
      try {
        return await this.#runIn(path, args, options, flag, io);
      } finally {
        this.#FS.chdir(PROJECT);
      }
    });
  }

  async #runIn(path, args, options, flag, io) {
    {
      const t0 = now();
      this.#M.ccall('tg_args_clear', null, [], []);
      for (const a of args) this.#M.ccall('tg_args_push', null, ['string'], [String(a)]);
      const started = this.#guard(() => this.#M.ccall('tg_run_start', 'number', ['string'], [String(path)]), io);
      io.flush();
      let diagnostics = [];
      if (!started) diagnostics = JSON.parse(this.#M.ccall('tg_reply', 'string', [], []));
      else await this.#slices(options, flag, io, t0, (budget) => this.#M._tg_run_step(budget), () => this.#M._tg_run_stop(),
        () => this.#M._tg_run_ticks());
      const error = started ? JSON.parse(this.#M.ccall('tg_run_error', 'string', [], [])) : null;
      const result = {
        exitCode: this.#M._tg_run_exit_code(),
        error,
        stopped: error?.category === 'tgInterrupt',
        diagnostics,
        ticks: this.#M._tg_run_ticks(),
        elapsedMs: now() - t0,
        ...this.#memoryUse(true),
      };
      this.#M._tg_run_end();
      return result;
    }
  }

  // Ends the running program (or REPL input) at its next loop back-edge or call, as a
  // tgInterrupt "interrupted" error with its position; the engine stays usable.
  stop() {
    if (this.#busy) this.#stopRequested = true;
  }

  // An interactive session like `tglang repl`: eval(input) compiles and runs one input
  // against the earlier ones (an expression without ';' is printed; :help, :modules,
  // :types answer as there), resolving to {ok, stdout, stderr, stopped}; output is also
  // streamed to onStdout/onStderr. isComplete(text) says whether text can be sent yet
  // (balanced brackets) or needs another line. reset() forgets every earlier input.
  repl() {
    this.#usable();
    const engine = this;
    return {
      isComplete: (text) => engine.#M.ccall('tg_repl_is_complete', 'number', ['string'], [String(text)]) === 1,
      eval: (input, options = {}) => engine.#replEval(String(input), options),
      stop: () => engine.stop(),
      reset: () => engine.#M._tg_repl_reset(),
    };
  }

  async #replEval(input, options) {
    this.#usable();
    const flag = this.#checkOptions(options);
    let stdout = '', stderr = '';
    const io = this.#outputTo({
      onStdout: (s) => { stdout += s; options.onStdout?.(s); },
      onStderr: (s) => { stderr += s; options.onStderr?.(s); },
    });
    return this.#exclusive('repl', async () => {
      const t0 = now();
      if (input.trim() === '') return { ok: true, stdout, stderr, stopped: false };
      const state = this.#guard(() => this.#M.ccall('tg_repl_begin', 'number', ['string'], [input]), io);
      io.flush();
      let ok = state === 2;
      if (state === 1) {
        await this.#slices(options, flag, io, t0, (b) => this.#M._tg_repl_step(b), () => this.#M._tg_repl_stop(), null);
        ok = this.#M._tg_repl_succeeded() === 1;
      }
      return { ok, stdout, stderr, stopped: !ok && /tgInterrupt: interrupted/.test(stderr) };
    });
  }

  // Editor services from the real compiler (core/api/language_services.h) at a 1-based
  // LINE and COLUMN of PATH, read with its imports from the project (unsaved text must be
  // written first): KIND 'complete' (or 'completion'), 'hover', 'signature' or
  // 'definition'. Returns that service's JSON (docs/language_services.md) as an object;
  // broken code still gets answers, a bad position an empty one.
  services(kind, path, line, column) {
    this.#usable();
    const k = String(kind);
    if (!['complete', 'completion', 'hover', 'signature', 'definition'].includes(k))
      throw new EngineError(`services: unknown service '${k}' (complete, hover, signature, definition)`);
    const at = (v, what) => {
      if (!Number.isInteger(v)) throw new EngineError(`services: ${what} must be an integer, got ${v}`);
      return v;
    };
    const l = at(line, 'line'), c = at(column, 'column');
    return JSON.parse(this.#guard(() => this.#M.ccall('tg_services', 'string', ['string', 'string', 'number', 'number'],
                                                      [k, String(path), l, c])));
  }

  // ---- internals

  // The slice loop shared by run and the REPL: step, hand output over, report progress,
  // yield, and turn a stop request into the VM's interrupt before the next slice.
  async #slices(options, flag, io, t0, step, requestStop, ticks) {
    const fixedBudget = options.sliceBudget;
    const sliceMs = options.sliceMs ?? DEFAULT_SLICE_MS;
    let budget = fixedBudget ?? 1 << 16;
    this.#stopRequested = false;
    if (flag) Atomics.store(flag, 0, 0);
    for (;;) {
      if (this.#stopRequested || (flag && Atomics.load(flag, 0) !== 0)) requestStop();
      const s0 = now();
      const done = this.#guard(() => step(budget), io);
      const took = now() - s0;
      io.flush();
      options.onProgress?.({ elapsedMs: now() - t0, ticks: ticks ? ticks() : undefined, ...this.#memoryUse() });
      if (done) return;
      // aim at sliceMs per slice: the tick rate differs by program (a tick is a loop turn
      // or a call, whatever work it does) and over time (V8 swapping in optimised code, a
      // busy machine: 100x swings were seen), so grow slowly (x2) and shrink at once
      if (fixedBudget === undefined)
        budget = Math.min(MAX_BUDGET, Math.max(MIN_BUDGET, Math.round(budget * Math.min(2, sliceMs / Math.max(took, 0.05)))));
      await this.#yield();
    }
  }

  // malloc's count walks every heap chunk (4 ms with a million live strings), so it is
  // re-read only after 50 times its own cost has passed: at most 2% of a run's time, and
  // fresh every slice for the small heaps of most programs.
  #heapInUse = 0;
  #heapReadAt = -Infinity;
  #heapReadCost = 0;
  #memoryUse(fresh = false) {
    const t = now();
    if (fresh || t - this.#heapReadAt >= 50 * this.#heapReadCost) {
      this.#heapInUse = this.#M._tg_heap_in_use();
      this.#heapReadAt = t;
      this.#heapReadCost = now() - t;
    }
    return { memoryBytes: this.#heapInUse, heapBytes: this.#memory.buffer.byteLength };
  }

  // Hands the C++ side's buffered stdout/stderr to the callbacks.
  #outputTo({ onStdout, onStderr }) {
    const take = (stream, cb) => {
      const n = this.#M._tg_output_size(stream);
      if (n === 0) return;
      const p = this.#M._tg_output_data(stream);
      const text = this.#decoder.decode(this.#M.HEAPU8.subarray(p, p + n));
      cb?.(text);
    };
    return {
      onStderr,
      flush: () => {
        take(1, onStdout);
        take(2, onStderr);
        this.#M._tg_output_clear();
      },
    };
  }

  // Checks the options a run or REPL input takes before anything starts; the flag or null.
  #checkOptions({ interruptFlag, sliceBudget, sliceMs }) {
    if (sliceBudget !== undefined && !(Number.isFinite(sliceBudget) && sliceBudget > 0))
      throw new RangeError('sliceBudget must be a positive number of ticks');
    if (sliceMs !== undefined && !(Number.isFinite(sliceMs) && sliceMs > 0))
      throw new RangeError('sliceMs must be a positive number of milliseconds');
    return this.#checkFlag(interruptFlag);
  }

  #checkFlag(flag) {
    if (flag === undefined) return null;
    if (!(flag instanceof Int32Array)) throw new TypeError('interruptFlag must be an Int32Array (on a SharedArrayBuffer)');
    return flag;
  }

  async #exclusive(what, fn) {
    if (this.#busy) throw new EngineError(`the engine is busy with a ${this.#busy}: one run or REPL input at a time`);
    this.#busy = what;
    this.#setPrintTarget(null);
    try {
      return await fn();
    } finally {
      this.#busy = null;
      this.#stopRequested = false;
    }
  }

  // A failure of the wasm instance itself (an abort, V8's own stack limit) unwinds through
  // C++ without its clean-up: the instance is then not trusted again.
  #guard(fn, io) {
    if (io) this.#setPrintTarget(io.onStderr ?? null);
    try {
      return fn();
    } catch (e) {
      this.#broken = e instanceof Error ? e.message : String(e);
      throw new EngineError(`the engine failed and must be recreated (createEngine): ${this.#broken}`);
    }
  }

  #usable() {
    if (this.#broken) throw new EngineError(`the engine failed earlier and must be recreated: ${this.#broken}`);
  }
}
