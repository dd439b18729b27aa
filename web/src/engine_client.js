// The page's side of the engine worker (engine.worker.js): requests as promises, streamed
// output as callbacks, and Stop that always works.
//
// Stop: with SharedArrayBuffer (a cross-origin isolated page) a shared flag the engine reads
// between slices, and a 'stop' message as well (the worker reads messages between slices
// too). If the run has not ended STOP_GRACE_MS later (a long native call, a wedged
// instance), the worker is terminated and a spare one, started and loaded in advance, takes
// over with the project's files: the next run does not wait for a wasm compile.
const STOP_GRACE_MS = 300;
// A wasm memory never shrinks: after a run that grew it past this, the worker is swapped for
// the warm spare so that the tab gives the memory back (an OOM run leaves ~1 GB behind).
const RECYCLE_HEAP_BYTES = 384 << 20;

class WorkerHandle {
  constructor(workerUrl) {
    this.worker = new Worker(workerUrl, { type: 'module' });
    this.flag = typeof SharedArrayBuffer === 'function' && self.crossOriginIsolated
      ? new Int32Array(new SharedArrayBuffer(4)) : null;
    this.pending = new Map();   // id -> {resolve, reject, onStdout, onStderr, onProgress}
    this.nextId = 1;
    this.onBroken = null;
    this.worker.onmessage = (e) => this.#receive(e.data);
    this.worker.onerror = (e) => {
      const message = `engine worker failed to load: ${e.message ?? 'unknown error'}`;
      for (const p of this.pending.values()) p.reject(new Error(message));
      this.pending.clear();
      this.onBroken?.(message);
    };
    this.ready = this.request('init', { flag: this.flag?.buffer ?? null, maxMemoryMB: 1024 });
  }

  request(type, body = {}, callbacks = {}, transfer = []) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, ...callbacks });
      this.worker.postMessage({ type, id, ...body }, transfer);
    });
  }

  #receive(msg) {
    if (msg.type === 'broken') { this.onBroken?.(msg.message); return; }
    if (msg.type === 'ready') return;
    const p = this.pending.get(msg.id);
    if (!p) return;
    if (msg.type === 'stdout') p.onStdout?.(msg.text);
    else if (msg.type === 'stderr') p.onStderr?.(msg.text);
    else if (msg.type === 'progress') p.onProgress?.(msg);
    else if (msg.type === 'reply') {
      this.pending.delete(msg.id);
      if (msg.ok) p.resolve(msg.value); else p.reject(new Error(msg.error));
    }
  }

  stop() {
    if (this.flag) Atomics.store(this.flag, 0, 1);
    this.worker.postMessage({ type: 'stop' });
  }

  terminate(reason) {
    this.worker.terminate();
    for (const p of this.pending.values()) p.reject(Object.assign(new Error(reason), { terminated: true }));
    this.pending.clear();
  }
}

export { STOP_GRACE_MS };

export class EngineClient {
  #url;
  #active;
  #spare = null;
  #synced = new Map();       // path -> the data object last sent to the active worker
  #busy = null;              // {kind: 'run'|'repl', promise, finish}
  onStatus = () => {};       // (text) engine state for the status bar
  onReplaced = () => {};     // (reason, {stop}) the worker was replaced (REPL state is gone); stop: by Stop's watchdog
  hasServices = false;       // the engine answers language-service requests (engine.services)

  constructor(workerUrl) {
    this.#url = workerUrl;
    this.#active = this.#start();
    this.ready = this.#active.ready.then((info) => {
      this.hasServices = info.services;
      this.crossOriginIsolated = info.crossOriginIsolated;
      // the spare loads after the first engine, so it does not slow the page's start
      this.#spare = this.#start();
      return info;
    });
  }

  #start() {
    const h = new WorkerHandle(this.#url);
    let loaded = false;
    h.ready.then(() => { loaded = true; }, () => {});
    // a worker that failed after it had loaded is replaced; one that never loaded is not
    // (the next would fail the same way: the failure is reported through `ready`)
    h.onBroken = (message) => {
      if (h === this.#active && loaded) this.#replace(`the engine failed (${message}); restarted it`);
      else if (h === this.#spare) this.#spare = null;
    };
    return h;
  }

  get busy() { return this.#busy?.kind ?? null; }
  get stopMode() { return this.#active.flag ? 'shared flag' : 'message'; }

  // Makes the worker's project folder equal to `files` (a Map path -> string|Uint8Array):
  // only changed files travel.
  async sync(files) {
    const write = [];
    const remove = [];
    for (const [path, data] of files) if (this.#synced.get(path) !== data) write.push({ path, data });
    for (const path of this.#synced.keys()) if (!files.has(path)) remove.push(path);
    if (!write.length && !remove.length) return;
    await this.#active.ready;
    const handle = this.#active;
    await handle.request('files', { write, remove });
    if (handle !== this.#active) return;   // replaced meanwhile: the new one got everything
    for (const { path, data } of write) this.#synced.set(path, data);
    for (const path of remove) this.#synced.delete(path);
  }

  async check(files, path) {
    if (this.#busy) await this.#busy.promise.catch(() => {});
    await this.sync(files);
    return this.#active.request('check', { path });
  }

  async services(files, kind, path, line, col) {
    if (!this.hasServices || this.#busy) return null;
    await this.sync(files);
    return this.#active.request('services', { kind, path, line, col });
  }

  async read(path) {
    return this.#active.request('read', { path });
  }

  // Resolves to the engine's run result plus {outputs: [{path, size, data}]}.
  async run(files, path, args, callbacks) {
    const result = await this.#exclusive('run', async (handle) => {
      await this.sync(files);
      return handle.request('run', { path, args }, callbacks);
    });
    if (result.heapBytes > RECYCLE_HEAP_BYTES && !result.killed) {
      this.#replace(`the run left the engine holding ${Math.round(result.heapBytes / (1 << 20))} MB; it was swapped for a fresh one to free it`);
      result.recycled = true;
    }
    return result;
  }

  // How many times the worker was replaced (watchdog, failure, memory).
  replacements = 0;

  repl(input, callbacks) {
    return this.#exclusive('repl', (handle) => handle.request('repl', { input }, callbacks));
  }

  replComplete(text) { return this.#active.request('replComplete', { text }); }
  replReset() { return this.#active.request('replReset'); }

  // One run or REPL input at a time; `busy` is taken before any await, so two Run presses
  // in the same moment (a key binding and a button) start one run.
  async #exclusive(kind, fn) {
    if (this.#busy) throw new Error(`the engine is busy with a ${this.#busy.kind}`);
    let finish;
    const ended = new Promise((resolve) => { finish = resolve; });
    const busy = { kind, finish, handle: null, promise: null };
    this.#busy = busy;
    const work = this.#active.ready.then(() => {
      busy.handle = this.#active;
      if (busy.stopRequested) busy.handle.stop();
      return fn(busy.handle);
    });
    // a run the watchdog ended resolves through `ended` instead of the dead worker
    busy.promise = Promise.race([work, ended]);
    try {
      return await busy.promise;
    } finally {
      if (this.#busy === busy) this.#busy = null;
    }
  }

  // Stop the run or REPL input in progress. Resolves when it has ended.
  stop() {
    const busy = this.#busy;
    if (!busy) return Promise.resolve();
    if (busy.handle) busy.handle.stop();
    else busy.stopRequested = true;   // still waiting for the engine to load
    const timer = setTimeout(() => {
      if (this.#busy !== busy) return;
      this.#replace(`the engine did not stop within ${STOP_GRACE_MS} ms; it was restarted`, { stop: true });
      busy.finish({
        exitCode: 1, stopped: true, killed: true, outputs: [], diagnostics: [], ticks: 0, elapsedMs: 0,
        error: { category: 'tgInterrupt', message: 'interrupted (the engine was restarted)', file: '', line: 0, column: 0, text: '' },
      });
    }, STOP_GRACE_MS);
    return busy.promise.catch(() => {}).finally(() => clearTimeout(timer));
  }

  // Terminates the active worker and promotes the spare (its files re-sent).
  #replace(reason, info = {}) {
    this.replacements++;
    const old = this.#active;
    this.#active = this.#spare ?? this.#start();
    this.#spare = null;
    old.terminate(reason);
    const files = new Map(this.#synced);
    this.#synced.clear();
    this.#active.ready.then(() => { this.#spare = this.#start(); });
    this.sync(files).catch(() => {});
    this.onReplaced(reason, info);
  }
}
