#!/usr/bin/env bash
# Runs every test: formatting, lints, docs, native tests, wasm tests in
# headless Chromium, and the node and browser tests of the packed npm package.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
step() { printf '\n== %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --check
step "cargo clippy --all-targets -- -D warnings"
cargo clippy --all-targets -- -D warnings
step "cargo clippy --target wasm32-unknown-unknown -- -D warnings"
cargo clippy --target wasm32-unknown-unknown --all-targets -- -D warnings
step "cargo doc (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --quiet
step "cargo test (the fuzz run, tests/fuzz.rs, writes target/fuzz/corpus.jsonl)"
cargo test
step "wasm-pack test --headless --chrome (tests/web.rs)"
wasm-pack test --headless --chrome -- --test web
step "npm run build"
bash scripts/build-wasm.sh
step "fuzz: the same corpus and wrong-typed options through the wasm build in Node"
node tests/fuzz/run.mjs
step "node tests of the packed package"
node tests/node/run.mjs
step "browser tests of the packed package (static page, module worker, Vite build) and tsc --strict"
node tests/browser/run.mjs
step "demo and docs: build dist/demo with its documentation site (every export documented, no broken link), then the end-to-end tests (screenshots in target/demo-screenshots/)"
bash scripts/build-demo.sh
node tests/demo/run.mjs
