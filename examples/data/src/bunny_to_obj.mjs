// Writes the npm package "bunny" (the Stanford bunny, Mikola Lysenko's low-resolution
// copy) as OBJ: node bunny_to_obj.mjs path/to/node_modules/bunny > bunny.obj
import { createRequire } from "node:module";
import path from "node:path";
const require = createRequire(import.meta.url);
const bunny = require(path.resolve(process.argv[2] ?? "node_modules/bunny"));
const lines = ["# Stanford bunny, from the npm package bunny 1.0.1 (examples/data/src/bunny_to_obj.mjs)"];
for (const [x, y, z] of bunny.positions) lines.push(`v ${x} ${y} ${z}`);
for (const [a, b, c] of bunny.cells) lines.push(`f ${a + 1} ${b + 1} ${c + 1}`);
process.stdout.write(lines.join("\n") + "\n");
