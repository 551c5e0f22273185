#!/usr/bin/env bash
# CTest fixture for the headless-browser test of bipedgen report: installs
# Debian's chromium through scripts/bootstrap (its BIPEDGEN_EXTRA_PACKAGES), only
# for this test. Never fails: when chromium cannot be installed (no network, no
# root, no apt), the browser test finds no browser and is skipped with a message.
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
for b in "${BIPEDGEN_CHROMIUM:-}" chromium chromium-browser; do
  if [[ -n "$b" ]] && command -v "$b" >/dev/null 2>&1; then
    echo "setup_chromium: using $(command -v "$b")"
    exit 0
  fi
done
echo "setup_chromium: installing Debian's chromium for the browser test (scripts/bootstrap)"
if BIPEDGEN_EXTRA_PACKAGES="chromium" timeout "${BIPEDGEN_CHROMIUM_INSTALL_TIMEOUT:-900}" "$root/scripts/bootstrap"; then
  command -v chromium >/dev/null 2>&1 && { echo "setup_chromium: installed $(command -v chromium)"; exit 0; }
fi
echo "setup_chromium: could not install chromium; the browser test will be skipped" >&2
exit 0
