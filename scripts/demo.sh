#!/usr/bin/env bash
# Builds the demo into dist/demo/ and serves it on http://localhost:${PORT:-8080}.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build-demo.sh
exec node scripts/serve.mjs dist/demo
