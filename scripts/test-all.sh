#!/usr/bin/env bash
# Every test of the project, in one command (the README's test command).
# It first installs what the tests need (scripts/setup-test-env.sh, idempotent).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-test-env.sh

# Rust: unit, integration and doc tests of every crate. The command line turns on the
# core's `serde` feature, so the core's tests here include its serde round trips; the
# `adams` method is on too, with the bundled SUNDIALS 7 (`cvode-vendored`).
cargo test --workspace --release --features flexarm/cvode-vendored

# Lints, with every feature (`cvode-vendored` included), with the core on its own (no
# `serde`, no `cvode`: selecting only flexarm-core keeps the command line's features out of
# its build), and with the core on the system's SUNDIALS 6 (`cvode`), whose branch of
# integrate/cvode_context.rs the other two do not compile.
cargo clippy --workspace --all-targets --all-features -- -D warnings
cargo clippy -p flexarm-core --all-targets -- -D warnings
cargo clippy -p flexarm-core --all-targets --features cvode -- -D warnings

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
