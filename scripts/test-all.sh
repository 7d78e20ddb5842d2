#!/usr/bin/env bash
# Every test of the project, in one command (the README's test command).
# It first installs what the tests need (scripts/setup-test-env.sh, idempotent).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-test-env.sh

# Rust: unit, integration and doc tests of every crate.
cargo test --workspace --release

# Python: the flexarm package (installed into .venv by the setup script) against the
# command line just built (target/release/flexarm). Exit code 5 means pytest found no
# test: that is a failure here, not a pass.
status=0
.venv/bin/python -m pytest -q -p no:cacheprovider crates/flexarm-py/tests || status=$?
if [ "$status" -eq 5 ]; then
  echo "pytest collected no tests in crates/flexarm-py/tests" >&2
  exit 1
fi
exit "$status"
