#!/usr/bin/env bash
# Opens a pancoat report in headless Chromium, checks that every figure
# rendered (the page's own load-time check, read back from the DOM) and saves
# a screenshot beside the report.
# usage: validation/check_report.sh results/report.html
set -euo pipefail
report=$(realpath "${1:?usage: check_report.sh REPORT.html}")
if ! command -v chromium >/dev/null 2>&1; then
    apt-get update -qq && apt-get install -y -qq chromium >/dev/null
fi
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --user-data-dir="$(mktemp -d)" --virtual-time-budget=10000)
dom=$(chromium "${flags[@]}" --dump-dom "file://$report" 2>/dev/null)
line=$(grep -o 'rendered [0-9]* of [0-9]* figures' <<<"$dom" || true)
shot="$(dirname "$report")/report-screenshot.png"
chromium "${flags[@]}" --window-size=1280,4000 --screenshot="$shot" "file://$report" >/dev/null 2>&1 || true
echo "${line:-no render check found}; screenshot: $shot"
read -r ok total < <(sed -E 's/rendered ([0-9]+) of ([0-9]+) figures/\1 \2/' <<<"$line")
[[ -n "${ok:-}" && "$ok" == "$total" && "$total" -gt 0 ]]
