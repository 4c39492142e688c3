#!/usr/bin/env bash
# Writes a self-contained static site (relative URLs only) to dist/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build-wasm.sh
rm -rf dist/demo
mkdir -p dist/demo/polyddg/pkg dist/demo/meshes
cp -r www/. dist/demo/
cp index.js dist/demo/polyddg/
cp pkg/polyddg.js pkg/polyddg_bg.wasm dist/demo/polyddg/pkg/
cp meshes/*.obj meshes/PROVENANCE.md dist/demo/meshes/
echo "demo written to dist/demo/"
