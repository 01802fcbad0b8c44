#!/usr/bin/env bash
# Headless Chromium that stays on this host: every host name resolves to nothing but 127.0.0.1
# and localhost, requests to anything else go to a closed local port (a proxy nobody serves),
# and the background traffic Chromium starts by itself (updates, metrics, safe browsing, sync,
# field trials) is switched off. The DevTools endpoint listens on 127.0.0.1 only. The tests and
# bench/browser-latency.sh start Chromium through this script alone.
#
#   tests/system/headless-chromium.sh CDP_PORT PROFILE_DIR URL [more chromium flags]
set -euo pipefail
cdp_port="$1" profile="$2" url="$3"
shift 3
exec chromium --headless --no-sandbox --disable-gpu --no-first-run --no-default-browser-check \
  --disable-background-networking --disable-component-update --disable-sync --disable-default-apps \
  --disable-domain-reliability --disable-client-side-phishing-detection --disable-breakpad \
  --metrics-recording-only --no-pings --disable-features=OptimizationHints,MediaRouter,Translate \
  --host-resolver-rules="MAP * ~NOTFOUND, EXCLUDE localhost, EXCLUDE 127.0.0.1" \
  --proxy-server="127.0.0.1:9" --proxy-bypass-list="127.0.0.1;localhost" \
  --remote-debugging-address=127.0.0.1 --remote-debugging-port="$cdp_port" \
  --user-data-dir="$profile" --window-size=1200,900 "$@" "$url"
