// The README's quick start, run as written against the installed package.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { readFileSync, writeFileSync } from "node:fs";
import { createRequire } from "node:module";

test("the README quick start runs as written and prints what it says", () => {
  const readme = readFileSync(createRequire(import.meta.url).resolve("polyddg/package.json").replace(/package\.json$/, "README.md"), "utf8");
  const block = readme.match(/## Quick start\s+```js\n([\s\S]*?)```/);
  assert.ok(block, "the README has a JavaScript quick start");
  writeFileSync("quick-start.mjs", block[1]);
  const output = execFileSync("node", ["quick-start.mjs"], { encoding: "utf8" });
  // The cube's corners are all alike: positive mean curvature, and a Poisson solve that converges.
  const h = Number(/mean curvature at vertex 0: ([\d.-]+)/.exec(output)?.[1]);
  assert.ok(h > 0, `mean curvature ${h} (output: ${output})`);
  const [, iterations, residual] = /Poisson: (\d+) iterations, residual ([\d.e+-]+)/.exec(output) ?? [];
  assert.ok(Number(iterations) > 0 && Number(residual) < 1e-9, output);
});
