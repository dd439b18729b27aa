// The engine as the Studio will run it: in a module Worker, loaded with streaming
// compilation, stopped by a message and by a shared flag (page.html drives it).
const streaming = { calls: 0 };
const instantiateStreaming = WebAssembly.instantiateStreaming;
WebAssembly.instantiateStreaming = (...a) => { streaming.calls++; return instantiateStreaming(...a); };

// imported in the handler: onmessage must be set before the first message arrives
let createEngine;
let engine = null;
const results = { stops: {} };

async function spin(how, flag) {
  engine.writeFile('spin.tg', 'int i = 0;\nwhile true {\n  i = i + 1;\n}\n');
  let told = false;
  const r = await engine.run('spin.tg', [], {
    interruptFlag: how === 'flag' ? flag : undefined,
    onProgress: () => { if (!told) { told = true; postMessage({ type: 'spinning', how }); } },
  });
  postMessage({ type: 'stopped', how });
  results.stops[how] = { stopped: r.stopped, error: r.error && `${r.error.file}:${r.error.line}: ${r.error.category}` };
}

self.onmessage = async (ev) => {
  const m = ev.data;
  if (m.type === 'stop') engine.stop();
  if (m.type === 'latency') {
    results.stops[m.how].latencyMs = m.latencyMs;
    maybeDone();
  }
  if (m.type !== 'start') return;
  try {
    ({ createEngine } = await import('../engine.mjs'));
    const t0 = performance.now();
    engine = await createEngine();
    results.loadMs = performance.now() - t0;
    results.streamingCalls = streaming.calls;
    engine.writeFile('lib.tg', 'func twice(int x) -> int { return 2 * x; }\n');
    engine.writeFile('main.tg', 'import "lib.tg" as lib;\nprint("hello", lib::twice(21));\n');
    let out = '';
    const r = await engine.run('main.tg', [], { onStdout: (s) => { out += s; } });
    results.hello = { exitCode: r.exitCode, out };
    await spin('message');
    if (m.flag) await spin('flag', m.flag);
    out = '';
    await engine.run('main.tg', [], { onStdout: (s) => { out += s; } });
    results.afterStops = out;
    results.flagTested = !!m.flag;
  } catch (e) {
    results.error = String(e && e.stack || e);
  }
  finished = true;
  maybeDone();
};
let finished = false;
function maybeDone() {
  // the page sends each stop's latency after it hears the stop; wait for those too
  const want = results.flagTested ? ['message', 'flag'] : ['message'];
  if (finished && (results.error || want.every((h) => results.stops[h]?.latencyMs !== undefined)))
    postMessage({ type: 'done', results });
}
