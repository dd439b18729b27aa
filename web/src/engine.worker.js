// The tgLang engine in its own Web Worker: the compiler and VM (WebAssembly) never block the
// page, and a program that does not stop can be ended by terminating this worker.
//
// Messages in:  init {flag?}; files {write:[{path,data}], remove:[path]}; check {id,path};
//   run {id,path,args}; stop; repl {id,input}; replReset; replComplete {id,text};
//   services {id,kind,path,line,col}; read {id,path}
// Messages out: ready {services}; stdout/stderr {id,text}; progress {id,...};
//   reply {id, ok, value | error}; broken {message} (the wasm instance failed: replace me)
import { createEngine } from '../../wasm/engine.mjs';   // bundled in; it loads the module below

let engine = null;
let interruptFlag = null;   // Int32Array on a SharedArrayBuffer from the page, or null
let repl = null;
const projectFiles = new Set();  // paths the page wrote (sources and inputs); others are outputs
let queue = Promise.resolve();
let stopAsked = false;      // a 'stop' message came during the current run
const PROGRESS_MS = 100;

// A program can print faster than any terminal shows (a print loop makes ~50 MB/s): output
// goes to the page through a token bucket (bursts of OUTPUT_BURST bytes, OUTPUT_RATE bytes a
// second); beyond it, output is counted and dropped, and the page is told how much was left
// out, so the page stays responsive (and Stop stays fast) whatever the program prints.
const OUTPUT_BURST = 2 << 20;
const OUTPUT_RATE = 1 << 20;
function outputGate(id) {
  let tokens = OUTPUT_BURST;
  let last = performance.now();
  let skipped = 0;
  const notice = () => {
    const text = `\n[... ${skipped.toLocaleString('en')} bytes of output not shown: more than the terminal can take ...]\n`;
    skipped = 0;
    return text;
  };
  return {
    send(type, text) {
      const t = performance.now();
      tokens = Math.min(OUTPUT_BURST, tokens + (t - last) * OUTPUT_RATE / 1000);
      last = t;
      if (text.length > tokens) { skipped += text.length; return; }
      tokens -= text.length;
      post({ type, id, text: skipped ? notice() + text : text });
    },
    end() { if (skipped) post({ type: 'stderr', id, text: notice() }); },
  };
}   // messages that use the engine run one after another

const post = (msg, transfer) => self.postMessage(msg, transfer ?? []);

// A handler's answer whose buffers move to the page instead of being copied.
class Transfer {
  constructor(value, buffers) { this.value = value; this.buffers = buffers; }
}

function reply(id, fn) {
  return Promise.resolve().then(fn).then(
    (value) => (value instanceof Transfer
      ? post({ type: 'reply', id, ok: true, value: value.value }, value.buffers)
      : post({ type: 'reply', id, ok: true, value })),
    (e) => {
      const message = e?.message ?? String(e);
      post({ type: 'reply', id, ok: false, error: message });
      if (/must be recreated/.test(message)) post({ type: 'broken', message });
    });
}

// Files a run made (anything the page did not write), with their bytes for the page.
function collectOutputs() {
  const outputs = [];
  const transfer = [];
  for (const { path, size } of engine.listFiles()) {
    if (projectFiles.has(path)) continue;
    const bytes = engine.readFile(path);
    outputs.push({ path, size, data: bytes });
    transfer.push(bytes.buffer);
  }
  return { outputs, transfer };
}

const handlers = {
  async init(msg) {
    interruptFlag = msg.flag ? new Int32Array(msg.flag) : null;
    engine = await createEngine({
      moduleUrl: new URL('./engine/tglang_engine.mjs', import.meta.url).href,
      maxMemoryMB: msg.maxMemoryMB ?? 1024,
    });
    repl = engine.repl();
    return { services: typeof engine.services === 'function', crossOriginIsolated: self.crossOriginIsolated === true };
  },
  files(msg) {
    for (const path of msg.remove ?? []) {
      projectFiles.delete(path);
      try { engine.removeFile(path); } catch { /* already gone */ }
    }
    for (const { path, data } of msg.write ?? []) {
      engine.writeFile(path, data);
      projectFiles.add(path);
    }
    return null;
  },
  check(msg) {
    return engine.check(msg.path);
  },
  async run(msg) {
    // Outputs of an earlier run go first, so the list after this run is this run's own.
    for (const { path } of engine.listFiles()) if (!projectFiles.has(path)) engine.removeFile(path);
    const id = msg.id;
    // Progress at most every PROGRESS_MS, not every 10 ms slice: each message is work for
    // the page, and a page busy with them answers Stop late.
    let lastProgress = 0;
    const gate = outputGate(id);
    // Once Stop is asked for, stderr is held back until the run ends: a stopped run's
    // interrupt trace (error.text) is left out, the page prints one line of its own.
    stopAsked = false;
    let held = '';
    const stopping = () => stopAsked || (interruptFlag !== null && Atomics.load(interruptFlag, 0) !== 0);
    const result = await engine.run(msg.path, msg.args ?? [], {
      interruptFlag: interruptFlag ?? undefined,
      onStdout: (text) => gate.send('stdout', text),
      onStderr: (text) => { if (stopping()) held += text; else gate.send('stderr', text); },
      onProgress: (p) => {
        const t = performance.now();
        if (t - lastProgress < PROGRESS_MS) return;
        lastProgress = t;
        post({ type: 'progress', id, ...p });
      },
    });
    if (result.stopped && result.error?.text) {
      const at = held.lastIndexOf(result.error.text);
      if (at >= 0) held = held.slice(0, at) + held.slice(at + result.error.text.length);
    }
    if (held) gate.send('stderr', held);
    gate.end();
    const { outputs, transfer } = collectOutputs();
    return new Transfer({ ...result, outputs }, transfer);
  },
  async repl(msg) {
    const id = msg.id;
    const gate = outputGate(id);
    const r = await repl.eval(msg.input, {
      interruptFlag: interruptFlag ?? undefined,
      onStdout: (text) => gate.send('stdout', text),
      onStderr: (text) => gate.send('stderr', text),
    });
    gate.end();
    // the page has had the output already; the copies in r could be megabytes
    return { ok: r.ok, stopped: r.stopped };
  },
  replReset() { repl.reset(); return null; },
  replComplete(msg) { return repl.isComplete(msg.text); },
  services(msg) {
    if (typeof engine.services !== 'function') throw new Error('language services are not in this engine build');
    const answer = engine.services(msg.kind, msg.path, msg.line, msg.col);
    return typeof answer === 'string' ? JSON.parse(answer) : answer;
  },
  read(msg) {
    const bytes = engine.readFile(msg.path);
    return new Transfer(bytes, [bytes.buffer]);
  },
};

self.onmessage = (event) => {
  const msg = event.data;
  if (msg.type === 'stop') {   // not queued: it must reach a run in progress
    stopAsked = true;
    engine?.stop();
    return;
  }
  const handler = handlers[msg.type];
  if (!handler) { post({ type: 'reply', id: msg.id, ok: false, error: `unknown message ${msg.type}` }); return; }
  // init first; everything else waits for the one before (a check never interleaves a run)
  queue = queue.then(() => reply(msg.id, () => {
    if (!engine && msg.type !== 'init') throw new Error('the engine is not loaded');
    return handler(msg);
  }));
  if (msg.type === 'init') queue = queue.then(() => engine && post({ type: 'ready' }));
};
