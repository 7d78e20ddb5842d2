#!/usr/bin/env bash
# Installs what the tests need beyond the Rust toolchain. Idempotent: what is
# already there is kept.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo not found: install the Rust toolchain" >&2; exit 1; }
cargo --version
