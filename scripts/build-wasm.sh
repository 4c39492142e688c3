#!/usr/bin/env bash
# Builds the npm package in place: pkg/ holds the wasm module and its JS glue.
set -euo pipefail
cd "$(dirname "$0")/.."
wasm-pack build --release --target web --out-dir pkg --out-name polyddg --no-pack
rm -f pkg/.gitignore pkg/package.json
# wasm-opt from the npm package `binaryen` (a dev dependency). wasm-pack's own
# wasm-opt step is off: it would pick Debian's binaryen 108, whose output
# breaks wasm-bindgen's externref table at load time.
features=(--enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext
  --enable-mutable-globals --enable-reference-types --enable-multivalue)
if [[ -x node_modules/.bin/wasm-opt ]]; then
  node_modules/.bin/wasm-opt -O3 "${features[@]}" pkg/polyddg_bg.wasm -o pkg/polyddg_bg.opt.wasm
  mv pkg/polyddg_bg.opt.wasm pkg/polyddg_bg.wasm
else
  echo "note: node_modules/.bin/wasm-opt not found (run npm ci); the wasm is not size-optimized" >&2
fi
ls -l pkg/polyddg_bg.wasm
printf 'gzipped: %s bytes\n' "$(gzip -9c pkg/polyddg_bg.wasm | wc -c)"
