#!/usr/bin/env bash
# Installs what the tests need beyond the Rust toolchain. Idempotent: what is
# already there is kept.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo not found: install the Rust toolchain" >&2; exit 1; }
cargo --version

# SUNDIALS CVODE for the optional `adams` method. The Rust tests of scripts/test-all.sh and
# the Python wheel below use the cargo feature `cvode-vendored` (the SUNDIALS 7 bundled with
# sundials-sys, compiled optimized by CMake and linked statically), so that the command line
# and the package the tests compare are the same build; that needs cmake and libclang-dev
# (bindgen). The feature `cvode` (Debian's libsundials-dev 6.4, built without optimization)
# is still linted by test-all.sh, so its package is installed too. Skipped when all are
# installed. The plain build (`cargo run --release`) needs none of them.
installed() { [ "$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null)" = "install ok installed" ]; }
packages=(cmake libclang-dev libsundials-dev)
missing=()
for p in "${packages[@]}"; do installed "$p" || missing+=("$p"); done
if [ "${#missing[@]}" -gt 0 ]; then
    if command -v apt-get >/dev/null; then
        SUDO=""
        [ "$(id -u)" -eq 0 ] || SUDO="sudo"
        $SUDO apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
            "${missing[@]}"
    else
        echo "${missing[*]} not found and apt-get not available: install CMake, libclang" \
            "and SUNDIALS 6 for the cvode features" >&2
        exit 1
    fi
fi
echo "system SUNDIALS $(sed -n 's/^#define SUNDIALS_VERSION "\(.*\)"$/\1/p' /usr/include/sundials/sundials_config.h)"

# Python: a virtual environment in .venv with the pinned test requirements and the
# flexarm package built from crates/flexarm-py (by maturin, into target/wheels). Each step
# is skipped when what it would install is already there (stamps in .venv).
PYTHON=${PYTHON:-python3}
"$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 11))' \
  || { echo "$PYTHON is older than 3.11: set PYTHON=python3.11 (or newer)" >&2; exit 1; }
[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
req=scripts/python-requirements.txt
req_sum=$(sha256sum "$req" | cut -d' ' -f1)
if [ "$(cat .venv/.requirements.sha256 2>/dev/null)" != "$req_sum" ]; then
  .venv/bin/python -m pip install --quiet --upgrade pip
  .venv/bin/python -m pip install --quiet -r "$req"
  echo "$req_sum" > .venv/.requirements.sha256
fi
pkg_inputs=()
for p in Cargo.toml Cargo.lock crates/flexarm-py/Cargo.toml crates/flexarm-py/pyproject.toml \
  crates/flexarm-py/src crates/flexarm-py/python crates/flexarm/Cargo.toml crates/flexarm/src \
  crates/flexarm/assets crates/flexarm-core/Cargo.toml crates/flexarm-core/src; do
  if [ -e "$p" ]; then pkg_inputs+=("$p"); fi
done
pkg_sum=$(find "${pkg_inputs[@]}" -type f -not -path '*/__pycache__/*' -print0 | sort -z \
  | xargs -0 sha256sum | sha256sum | cut -d' ' -f1)
if [ "$(cat .venv/.flexarm-package.sha256 2>/dev/null)" != "$pkg_sum" ] \
  || ! .venv/bin/python -c 'import flexarm' 2>/dev/null; then
  rm -rf target/wheels
  # A local test build (with `cvode-vendored`, SUNDIALS linked statically), tagged plain
  # `linux` and not repaired into a manylinux wheel.
  .venv/bin/maturin build --release --quiet --manifest-path crates/flexarm-py/Cargo.toml \
    --features cvode-vendored --compatibility linux --auditwheel skip \
    --interpreter .venv/bin/python --out target/wheels
  .venv/bin/python -m pip install --quiet --no-deps --force-reinstall target/wheels/flexarm-*.whl
  echo "$pkg_sum" > .venv/.flexarm-package.sha256
fi
.venv/bin/python -c 'import flexarm; print("flexarm (Python)", flexarm.__version__)'

# Headless Chromium for the browser tests (crates/flexarm/tests/browser.rs): Debian's
# chromium package, software rendering; skipped when already installed.
if [ ! -x /usr/bin/chromium ]; then
    if command -v apt-get >/dev/null; then
        SUDO=""
        [ "$(id -u)" -eq 0 ] || SUDO="sudo"
        $SUDO apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium
    else
        echo "chromium not found and apt-get not available: install Chromium as /usr/bin/chromium" >&2
        exit 1
    fi
fi
/usr/bin/chromium --version
