#!/usr/bin/env bash
# Installs a headless browser for the browser test of `peristome tune`
# (tests/it/tune_browser.rs): Debian's chromium and chromium-driver, when either is missing.
# CI runs it from .ci/run (as root); by hand:
#
#   sudo bash scripts/browser-up.sh
#
# The test starts chromedriver itself (on a free loopback port) and stops it again.
set -euo pipefail

die() { echo "browser-up: $*" >&2; exit 1; }

if command -v chromium >/dev/null && command -v chromedriver >/dev/null; then
    echo "browser-up: $(chromium --version 2>/dev/null | head -1), $(chromedriver --version | head -1)"
    exit 0
fi
[ "$(id -u)" = 0 ] || die "chromium or chromedriver is missing; run as root to install them"
echo "browser-up: installing chromium and chromium-driver"
apt-get update -qq
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null
command -v chromium >/dev/null || die "chromium did not install"
command -v chromedriver >/dev/null || die "chromedriver did not install"
echo "browser-up: $(chromium --version 2>/dev/null | head -1), $(chromedriver --version | head -1)"
