#!/usr/bin/env bash
# Browser tests: serve dist/ on a free local port and run the playwright-core specs in tests/e2e.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -f "$here/tests/e2e/run.mjs" ]; then
  echo "[e2e] no browser tests yet"; exit 0
fi
cd "$here/tests/e2e" && node run.mjs "$here/dist"
