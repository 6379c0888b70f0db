#!/usr/bin/env bash
# The replay page's browser test needs Debian's `chromium` and the npm package `playwright-core`
# (no browser download: the test drives /usr/bin/chromium). Idempotent and quiet: installs only
# what is missing; playwright-core goes under target/browser-test/.
set -uo pipefail
cd "$(dirname "$0")/.."
if ! command -v chromium >/dev/null 2>&1; then
    if command -v apt-get >/dev/null 2>&1; then
        (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get -y -qq install chromium) \
            >/dev/null 2>&1 || echo "setup-browser: could not install chromium" >&2
    else
        echo "setup-browser: no apt-get, chromium not installed" >&2
    fi
fi
dir=target/browser-test
if [ ! -f "$dir/node_modules/playwright-core/package.json" ]; then
    if command -v npm >/dev/null 2>&1; then
        mkdir -p "$dir"
        [ -f "$dir/package.json" ] || echo '{"name":"helinav-browser-test","private":true}' >"$dir/package.json"
        PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm install --prefix "$dir" --no-audit --no-fund --silent \
            playwright-core@1 >/dev/null 2>&1 || echo "setup-browser: could not install playwright-core" >&2
    else
        echo "setup-browser: no npm, playwright-core not installed" >&2
    fi
fi
exit 0
