#!/usr/bin/env bash
# Installs the browser test's one dependency, puppeteer-core, exactly as
# package-lock.json pins it (npm ci). puppeteer-core downloads no browser:
# the test drives Debian's chromium (scripts/install-deps.sh installs it).
set -euo pipefail
cd "$(dirname "$0")"
npm ci --no-audit --no-fund --loglevel=error
