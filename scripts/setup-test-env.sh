#!/usr/bin/env bash
# Installs what the tests need beyond the Rust toolchain. Idempotent: what is
# already there is kept.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo not found: install the Rust toolchain" >&2; exit 1; }
cargo --version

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
