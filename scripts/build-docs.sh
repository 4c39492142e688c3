#!/usr/bin/env bash
# Builds the documentation site into $1 (default dist/demo/docs): the JavaScript
# reference and guides (TypeDoc, from index.d.ts and docs/), the Rust API
# (cargo doc) and the landing page, then checks every export is documented and
# no internal link is broken. Needs pkg/ (scripts/build-wasm.sh) for the check.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-dist/demo/docs}"
rm -rf "$out"
mkdir -p "$out"
node_modules/.bin/typedoc --out "$out/api"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --quiet
cp -r target/doc "$out/rust"
# rustdoc's help and settings pages link a crate list that --no-deps does not write.
printf '<!doctype html><meta charset="utf-8"><meta http-equiv="refresh" content="0; url=polyddg/index.html"><a href="polyddg/index.html">polyddg</a>\n' > "$out/rust/index.html"
cp docs/site/index.html "$out/index.html"
node scripts/check-docs.mjs "$out"
