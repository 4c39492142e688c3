#!/usr/bin/env bash
# Builds the npm package in place: pkg/ holds the wasm module and its JS glue.
set -euo pipefail
cd "$(dirname "$0")/.."
wasm-pack build --release --target web --out-dir pkg --out-name polyddg --no-pack
rm -f pkg/.gitignore pkg/package.json
ls -l pkg/polyddg_bg.wasm
