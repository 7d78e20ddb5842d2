#!/usr/bin/env bash
# Every test of the project, in one command (the README's test command).
# It first installs what the tests need (scripts/setup-test-env.sh, idempotent).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-test-env.sh

# Rust: unit, integration and doc tests of every crate.
cargo test --workspace --release
