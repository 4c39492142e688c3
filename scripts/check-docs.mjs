// Checks the built documentation site (scripts/build-docs.sh):
// - every name the package exports at run time, and every method and property of
//   Mesh and PreparedSolver, has its page or anchor in the JavaScript reference
//   (TypeDoc itself refuses to build when a declared item has no documentation);
// - no internal link or image is broken: every relative href/src resolves to a
//   file, and every #fragment on a reference page names an id of its target.
//
// Usage: node scripts/check-docs.mjs <site dir> (the folder holding index.html, api/ and rust/).
import { existsSync, readFileSync, readdirSync, statSync } from "node:fs";
import { dirname, join, relative, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const root = resolve(process.argv[2] ?? "dist/demo/docs");
const repo = join(dirname(fileURLToPath(import.meta.url)), "..");
const problems = [];

// ---- every runtime export is documented
const glue = await import(join(repo, "pkg", "polyddg.js"));
const entry = readFileSync(join(repo, "index.js"), "utf8");
const exported = new Set();
for (const m of entry.matchAll(/^export (?:async )?(?:function|const|class) (\w+)/gm)) exported.add(m[1]);
for (const m of entry.matchAll(/^export \{([^}]+)\}/gm)) m[1].split(",").forEach((n) => exported.add(n.trim().split(/\s+as\s+/).pop()));
const api = join(root, "api");
const page = (kind, name) => join(api, kind, `polyddg.${name}.html`);
for (const name of exported) {
  if (name.startsWith("__")) continue; // test hooks, not API
  if (!existsSync(page("functions", name)) && !existsSync(page("classes", name)) && !existsSync(page("variables", name))) {
    problems.push(`the export ${name} has no page in the JavaScript reference`);
  }
}
for (const cls of ["Mesh", "PreparedSolver"]) {
  const html = existsSync(page("classes", cls)) ? readFileSync(page("classes", cls), "utf8") : "";
  const members = [...Object.getOwnPropertyNames(glue[cls].prototype), ...Object.getOwnPropertyNames(glue[cls])].filter(
    (n) => !["constructor", "length", "name", "prototype"].includes(n) && !n.startsWith("__"),
  );
  for (const member of members) {
    if (!html.includes(`id="${member.toLowerCase()}"`)) problems.push(`${cls}.${member} is not documented in the JavaScript reference`);
  }
  if (members.length < 3) problems.push(`${cls}: found only ${members.length} members at run time`);
}

// ---- links
function* htmlFiles(dir) {
  for (const name of readdirSync(dir)) {
    const path = join(dir, name);
    if (statSync(path).isDirectory()) yield* htmlFiles(path);
    else if (name.endsWith(".html")) yield path;
  }
}
const idsOf = new Map();
function ids(file) {
  if (!idsOf.has(file)) idsOf.set(file, new Set([...readFileSync(file, "utf8").matchAll(/\b(?:id|name)="([^"]+)"/g)].map((m) => m[1])));
  return idsOf.get(file);
}
let links = 0;
let files = 0;
for (const file of htmlFiles(root)) {
  files++;
  const html = readFileSync(file, "utf8");
  // rustdoc pages are checked for files only (their fragments are line numbers and generated ids).
  const checkFragments = !relative(root, file).startsWith("rust");
  for (const [, attribute] of html.matchAll(/\b(?:href|src)="([^"]*)"/g)) {
    // Absolute URLs, and templates inside inline scripts (rustdoc's "${f}"), are not links to check.
    if (/^(?:[a-z][a-z0-9+.-]*:|\/\/|data:)/i.test(attribute) || attribute === "" || attribute.includes("${")) continue;
    links++;
    const [pathPart, fragment] = attribute.split("#");
    const target = pathPart === "" ? file : resolve(dirname(file), decodeURI(pathPart.split("?")[0]));
    if (!existsSync(target)) {
      problems.push(`${relative(root, file)}: broken link ${attribute}`);
    } else if (checkFragments && fragment && target.endsWith(".html") && !ids(target).has(decodeURIComponent(fragment))) {
      problems.push(`${relative(root, file)}: ${attribute} names no anchor of its page`);
    }
  }
}
console.log(`docs: ${files} pages, ${links} internal links, ${exported.size} exports checked`);
if (problems.length) {
  console.log(problems.slice(0, 40).join("\n"));
  console.log(`docs: ${problems.length} problems`);
  process.exit(1);
}
