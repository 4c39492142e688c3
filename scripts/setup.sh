#!/usr/bin/env bash
# Installs every tool the build, the tests and the demo need, skipping what is
# already present. Safe to run again and again.
set -euo pipefail
cd "$(dirname "$0")/.."
say() { printf '\n== %s\n' "$*"; }

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi
rustup component list --installed | grep -q '^clippy' || rustup component add clippy
rustup component list --installed | grep -q '^rustfmt' || rustup component add rustfmt

if ! command -v wasm-pack >/dev/null; then
  say "installing wasm-pack (about 10 minutes)"
  cargo install wasm-pack
fi

# wasm-pack cannot download wasm-bindgen here: install the CLI whose version
# matches Cargo.lock exactly.
bindgen_version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [[ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$bindgen_version" ]]; then
  say "installing wasm-bindgen-cli $bindgen_version (about 10 minutes)"
  cargo install wasm-bindgen-cli --version "$bindgen_version" --force
fi

if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
  say "installing Chromium and ChromeDriver"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y chromium chromium-driver
fi

# npm dev dependencies (playwright-core, vite, typescript, three, binaryen):
# `npm ls` fails when any is missing or does not match the lock file.
if [[ -f package-lock.json ]] && ! npm ls --depth=0 >/dev/null 2>&1; then
  say "installing npm dev dependencies"
  npm ci --no-audit --no-fund
fi
