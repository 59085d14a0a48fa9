#!/usr/bin/env bash
# Installs only what is missing, following ../shared/docs/toolchain.md. Never downloads prebuilt
# binaries: everything comes from crates.io, npm or Debian's packages.
# Usage: scripts/setup.sh [native|web|browser|python|all]   (default: all)
set -euo pipefail
what=${1:-all}
here=$(cd "$(dirname "$0")/.." && pwd)
export PATH="$HOME/.cargo/bin:$PATH"

TRUNK_VERSION=0.21.14
WASM_BINDGEN_VERSION=0.2.130
# Trunk.toml asks for this wasm-opt version (tools/binaryen/package.json pins it).
BINARYEN_VERSION=132

log() { printf '[setup] %s\n' "$*"; }

need_web() {
  if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    log "adding the wasm32-unknown-unknown target"
    rustup target add wasm32-unknown-unknown
  fi
  if ! trunk --version 2>/dev/null | grep -q "$TRUNK_VERSION"; then
    log "installing trunk $TRUNK_VERSION from crates.io (about 12 min on 2 cores)"
    cargo install trunk --version "$TRUNK_VERSION" --locked
  fi
  if ! wasm-bindgen --version 2>/dev/null | grep -q "$WASM_BINDGEN_VERSION"; then
    # No --locked: its lock file pins a webpki-roots version the registry does not serve.
    log "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION from crates.io (about 5 min)"
    cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force
  fi
  if [ ! -x "$here/tools/binaryen/node_modules/.bin/wasm-opt" ]; then
    log "installing wasm-opt (binaryen $BINARYEN_VERSION, a Node build) from npm"
    (cd "$here/tools/binaryen" && npm ci --no-audit --no-fund --silent)
  fi
}

need_browser() {
  if ! command -v chromium >/dev/null 2>&1; then
    log "installing Debian chromium + chromium-driver"
    export DEBIAN_FRONTEND=noninteractive
    SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq chromium chromium-driver
  fi
  if [ ! -d "$here/tests/e2e/node_modules/playwright-core" ]; then
    log "installing playwright-core from npm (never its browser download)"
    (cd "$here/tests/e2e" && npm install --no-audit --no-fund --silent)
  fi
}

need_python() {
  # The Python tests' fresh venv needs venv and pip (Debian splits them out of python3).
  if ! python3 -c 'import venv, ensurepip' >/dev/null 2>&1; then
    log "installing Debian python3-venv + python3-pip"
    export DEBIAN_FRONTEND=noninteractive
    SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq python3 python3-venv python3-pip
  fi
}

case "$what" in
  native) ;;
  web) need_web ;;
  browser) need_browser ;;
  python) need_python ;;
  all) need_web; need_browser; need_python ;;
  *) echo "usage: $0 [native|web|browser|python|all]" >&2; exit 2 ;;
esac
log "ok ($what)"
