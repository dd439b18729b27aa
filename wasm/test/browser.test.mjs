// The engine in a real browser worker (Debian's Chromium, headless): streaming
// compilation, Stop by message and by a SharedArrayBuffer flag in a cross-origin isolated
// page. Skipped when chromium is not installed.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { spawn } from 'node:child_process';
import { existsSync, readFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, extname, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';

const chromium = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find(existsSync);
const root = fileURLToPath(new URL('../..', import.meta.url));  // the repository
const types = { '.html': 'text/html', '.mjs': 'text/javascript', '.js': 'text/javascript', '.wasm': 'application/wasm' };

test('engine in a Chromium module worker', { skip: !chromium && 'chromium not installed', timeout: 90000 }, async () => {
  let resolveResult;
  const result = new Promise((r) => { resolveResult = r; });
  const server = createServer((req, res) => {
    if (req.method === 'POST' && req.url === '/result') {
      let body = '';
      req.on('data', (c) => { body += c; });
      req.on('end', () => { res.end('ok'); resolveResult(JSON.parse(body)); });
      return;
    }
    const file = join(root, normalize(decodeURIComponent(req.url.split('?')[0])));
    if (!file.startsWith(root) || !existsSync(file)) { res.writeHead(404).end(); return; }
    // COOP + COEP: crossOriginIsolated, so the page may share a SharedArrayBuffer
    res.writeHead(200, { 'Content-Type': types[extname(file)] ?? 'application/octet-stream',
      'Cross-Origin-Opener-Policy': 'same-origin', 'Cross-Origin-Embedder-Policy': 'require-corp' });
    res.end(readFileSync(file));
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const profile = mkdtempSync(join(tmpdir(), 'tg-chromium-'));
  const url = `http://127.0.0.1:${server.address().port}/wasm/browser-check/page.html`;
  const browser = spawn(chromium, ['--headless=new', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', `--user-data-dir=${profile}`, url], { stdio: 'ignore', detached: true });  // its own process group
  try {
    let timer;
    const r = await Promise.race([result, new Promise((_, no) => { timer = setTimeout(() => no(new Error('no result in 60 s')), 60000); })]);
    clearTimeout(timer);
    console.log(`# browser: load ${r.loadMs?.toFixed(0)} ms, stop latency by message ${r.stops?.message?.latencyMs?.toFixed(1)} ms, by flag ${r.stops?.flag?.latencyMs?.toFixed(1)} ms`);
    assert.equal(r.error, undefined);
    assert.equal(r.crossOriginIsolated, true);
    assert.equal(r.streamingCalls, 1, 'compiled with WebAssembly.instantiateStreaming');
    assert.deepEqual(r.hello, { exitCode: 0, out: 'hello 42\n' });
    for (const how of ['message', 'flag']) {
      assert.equal(r.stops[how].stopped, true, how);
      assert.equal(r.stops[how].error, 'spin.tg:2: tgInterrupt', how);
      assert.ok(r.stops[how].latencyMs < 200, `${how}: ${r.stops[how].latencyMs} ms`);
    }
    assert.equal(r.afterStops, 'hello 42\n');
  } finally {
    const exited = browser.exitCode !== null || browser.signalCode !== null ? null
      : new Promise((r) => browser.once('exit', r));
    try {
      process.kill(-browser.pid);  // the browser and its renderer, GPU and helper processes
    } catch {}
    await exited;
    server.close();
    // the helpers may still be writing the profile for a moment after the browser exits
    rmSync(profile, { recursive: true, force: true, maxRetries: 20, retryDelay: 100 });
  }
});
