#!/usr/bin/env bash
# Checks an HTML report (summary.html) the way a reader would open it: every local file it links
# or embeds exists, and headless Chromium renders it with nothing in the JavaScript console.
# Usage: scripts/check-report.sh REPORT.html [SCREENSHOT.png]
# Exit 0 when clean, 1 with one line per problem otherwise, 2 on bad usage.
set -u
report="${1:-}"
shot="${2:-}"
if [[ -z "$report" || ! -f "$report" ]]; then
  echo "check-report: no such report: '${report}'" >&2
  exit 2
fi
browser="$(command -v chromium || command -v chromium-browser || true)"
if [[ -z "$browser" ]]; then
  echo "check-report: chromium is not installed (apt-get install chromium)" >&2
  exit 2
fi
dir="$(cd "$(dirname "$report")" && pwd)"
status=0
# 1. Local links and images (relative href/src values).
while IFS= read -r ref; do
  case "$ref" in
    http:* | https:* | data:* | "#"* | "") continue ;;
  esac
  if [[ ! -e "$dir/$ref" ]]; then
    echo "check-report: $report links a missing file: $ref"
    status=1
  fi
done < <(grep -oE '(href|src)="[^"]*"' "$report" | sed -E 's/^(href|src)="//; s/"$//')
# 2. Render it; any console message (errors, warnings, logs) is a problem.
profile="$(mktemp -d)"
log="$(mktemp)"
[[ -n "$shot" ]] || shot="$profile/shot.png"
timeout 120 "$browser" --headless=new --no-sandbox --disable-gpu --no-first-run \
  --user-data-dir="$profile" --enable-logging=stderr --v=0 --window-size=1100,1400 \
  --screenshot="$shot" "file://$dir/$(basename "$report")" >"$log" 2>&1
rc=$?
if [[ $rc -ne 0 || ! -s "$shot" ]]; then
  echo "check-report: chromium failed on $report (exit $rc)"
  status=1
fi
if grep -q ':CONSOLE' "$log"; then
  grep ':CONSOLE' "$log" | sed 's/^/check-report: console: /'
  status=1
fi
rm -rf "$profile" "$log"
exit $status
