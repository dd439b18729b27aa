// The conformance suite's run-mode tests through the engine (files in the virtual FS,
// sliced runs): the same stdout, exit code and stderr expectations as the CLI
// (tests/run_tg_test.py, tests/conformance/README.md). Tests needing what the engine does
// not take (env, stdin, test mode, quoted args) are left to the CLI's runs.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, statSync, existsSync } from 'node:fs';
import { join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createEngine } from '../engine.mjs';

const root = fileURLToPath(new URL('../../tests/conformance', import.meta.url));
const repo = fileURLToPath(new URL('../..', import.meta.url));
// the folders that exercise what the engine adds (entry points, errors, imports, output,
// slicing of loops and calls, files); the whole suite runs on the wasm CLI
const FOLDERS = readdirSync(root).filter((f) => statSync(join(root, f)).isDirectory()).sort();
// Not skipped silently: printing a value and a cached function's key recurse in C++ per
// level of nesting, and V8's default ~1 MB stack (a browser worker's) holds the wasm
// frames, so the engine's "nesting too deep" limit is 4000 levels, not the suite's 10000
// (the wasm CLI re-runs Node with --stack-size=4000). engine.test.mjs checks the limit.
const NEEDS_BIG_STACK = {
  'edge_cases/cached_by_value.tg': 'a cached key of 20000 nested collections',
  'edge_cases/deep_nesting.tg': 'printing 9999 nested collections',
};
const DIRECTIVE = /^\s*\/\/\s*(mode|args|expect-exit|expect-stderr|expect-stdout-re|env|input|tgvis)\s*:(.*)$/;

function directives(text) {
  const d = { mode: 'run', args: [], exit: 0, stderr: [], inputs: [], unsupported: [] };
  for (const line of text.split('\n')) {
    const m = DIRECTIVE.exec(line);
    if (!m) continue;
    const [key, value] = [m[1], m[2].trim()];
    if (key === 'mode') d.mode = value;
    else if (key === 'args' && !/["'\\]/.test(value)) d.args.push(...value.split(/\s+/).filter(Boolean));
    else if (key === 'expect-exit') d.exit = Number(value);
    else if (key === 'expect-stderr') d.stderr.push(value);
    else if (key === 'input') {  // SRC (relative to the repository) [DEST], as the driver copies it
      const [src, dest] = value.split(/\s+/);
      d.inputs.push([src, dest ?? src.split('/').pop()]);
    } else d.unsupported.push(key);
  }
  return d;
}

let engine = await createEngine({ maxMemoryMB: 2048 });
// a folder with its subfolders (helpers it imports), to run from there as the driver does
function copy(from) {
  for (const f of readdirSync(from)) {
    const p = join(from, f);
    if (statSync(p).isDirectory()) copy(p);
    else engine.writeFile(relative(root, p), readFileSync(p));
  }
}

for (const folder of FOLDERS) {
  const dir = join(root, folder);
  if (!existsSync(dir)) continue;
  const files = readdirSync(dir).filter((f) => statSync(join(dir, f)).isFile());
  copy(dir);
  for (const name of files.filter((f) => f.endsWith('.tg')).sort()) {
    const d = directives(readFileSync(join(dir, name), 'utf8'));
    const big = NEEDS_BIG_STACK[`${folder}/${name}`];
    const skip = d.mode !== 'run' ? `mode ${d.mode}` : d.unsupported.length ? `needs ${d.unsupported.join(', ')}`
      : big ? `past the engine's nesting limit (4000): ${big}` : false;
    test(`${folder}/${name}`, { skip }, async () => {
      const outFile = join(dir, name.replace(/\.tg$/, '.out'));
      const expected = existsSync(outFile) ? readFileSync(outFile, 'utf8').replace(/\r\n/g, '\n') : '';
      let stdout = '', stderr = '';
      let r;
      for (const [src, dest] of d.inputs) engine.writeFile(`${folder}/${dest}`, readFileSync(join(repo, src)));
      try {
        r = await engine.run(name, d.args, { cwd: folder,
          onStdout: (s) => { stdout += s; }, onStderr: (s) => { stderr += s; } });
      } catch (e) {
        engine = await createEngine({ maxMemoryMB: 2048 });  // for the tests after this one
        for (const f of FOLDERS) copy(join(root, f));
        throw e;
      }
      assert.equal(stdout, expected);
      assert.equal(r.exitCode, d.exit, stderr);
      for (const want of d.stderr) assert.ok(stderr.includes(want), `stderr lacks ${want}:\n${stderr}`);
    });
  }
}
