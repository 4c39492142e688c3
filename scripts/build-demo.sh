#!/usr/bin/env bash
# Writes a self-contained static site (relative URLs only) to dist/demo/: the
# page (www/), the package (index.js + pkg/), three.js from node_modules, and
# the sample meshes with their provenance, and the documentation site (docs/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build-wasm.sh
if [[ ! -f node_modules/three/build/three.module.js ]]; then
  echo "three.js is missing: run npm ci (scripts/setup.sh does)" >&2
  exit 1
fi
rm -rf dist/demo
mkdir -p dist/demo/polyddg/pkg dist/demo/meshes dist/demo/vendor/addons/controls
cp -r www/. dist/demo/
cp index.js dist/demo/polyddg/
cp pkg/polyddg.js pkg/polyddg_bg.wasm dist/demo/polyddg/pkg/
cp node_modules/three/build/three.module.js node_modules/three/build/three.core.js dist/demo/vendor/
cp node_modules/three/examples/jsm/controls/OrbitControls.js dist/demo/vendor/addons/controls/
cp node_modules/three/LICENSE dist/demo/vendor/three-LICENSE.txt
cp meshes/*.obj meshes/PROVENANCE.md dist/demo/meshes/
# The messy samples (the 95k-line plane.obj stays out of the site).
mkdir -p dist/demo/meshes/messy
cp meshes/messy/torus3_in.obj meshes/messy/prout.obj dist/demo/meshes/messy/
# The documentation site beside the demo (checked: every export documented, no broken links).
bash scripts/build-docs.sh dist/demo/docs
echo "demo written to dist/demo/ ($(du -sh dist/demo | cut -f1))"
