# crossvib — the two commands a newcomer needs are `make serve` and `make test`.
SHELL := /bin/bash
# tools/binaryen: the wasm-opt that trunk runs on release builds (scripts/setup.sh installs it).
export PATH := $(HOME)/.cargo/bin:$(CURDIR)/tools/binaryen/node_modules/.bin:$(PATH)

.PHONY: serve test setup test-native build-web test-e2e bench bench-web bench-side screenshots report clean-dist

## Build the web app and serve it on http://127.0.0.1:8080 (installs what is missing first).
serve: setup
	trunk serve --release --offline --address 127.0.0.1 --port 8080

## Every test: native (unit, integration, CLI), the wasm build, and the browser tests.
test: setup test-native build-web test-e2e

setup:
	scripts/setup.sh all

## Every crate of the workspace: the library (root), crates/validation, crates/cli.
test-native:
	cargo test --release --workspace --all-targets

build-web:
	trunk build --release --offline

test-e2e: build-web
	scripts/e2e.sh

## Benchmarks of each stage and of the whole chain (not part of `make test`).
bench:
	cargo bench --bench chain
	cargo bench --bench ground
	cargo bench --bench uncertainty
	cargo bench --bench map
	cargo bench --bench mitigate

## The web app in headless Chromium: navigation → first results, edit → updated plots (not a test).
bench-web: build-web
	scripts/setup.sh browser
	node scripts/bench-web.mjs dist

## The whole chain natively and in the browser's worker, one after the other on the same machine
## (issue 14: the worker within 2× native). Both: fresh chains on the default scenario, minima.
bench-side: build-web
	scripts/setup.sh browser
	cargo bench --bench chain 2>&1 | grep -E -A1 "chain, all stages, no cache|chain, 20 vehicle"
	node scripts/bench-web.mjs dist 1 7 | grep -A2 "^worker:"

## The validation report: every check of crates/validation/ into docs/validation.md and its SVG figures
## in docs/validation/ (crates/validation/tests/validation.rs fails when the committed report is stale).
report:
	cargo run --release --bin crossvib -- report -o docs/validation.md

## Screenshots (default view and a comparison, 1280×800 and phone) into tests/e2e/screenshots-tmp;
## also refreshes docs/screenshot.png for the README.
screenshots: build-web
	scripts/setup.sh browser
	cd tests/e2e && node screenshots.mjs ../../dist screenshots-tmp --readme
	cd tests/e2e && node screenshots-uncertainty.mjs ../../dist screenshots-tmp --readme
