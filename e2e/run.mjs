// Runs the Studio's browser tests and prints one summary line (scripts/test.sh, stage e2e).
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const here = path.dirname(fileURLToPath(import.meta.url));
const r = spawnSync(process.execPath, ['--test', '--test-concurrency=1', '--test-reporter=tap', path.join(here, 'studio.test.mjs')],
  { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] });
process.stdout.write(r.stdout);
const num = (k) => r.stdout.match(new RegExp(`^# ${k} (\\d+)`, 'm'))?.[1] ?? '?';
const stop = r.stdout.match(/# stop latency: [0-9.]+ ms/)?.[0].slice(2) ?? '';
const tti = r.stdout.match(/Run enabled \(engine loaded\) (\d+) ms/)?.[1];
console.log(`e2e tests: ${num('pass')} passed, ${num('fail')} failed;${stop ? ` ${stop};` : ''}${tti ? ` Run enabled after ${tti} ms` : ''}`);
process.exit(r.status ?? 1);
