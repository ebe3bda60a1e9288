#!/usr/bin/env bash
# Opens an HTML report in headless Chromium and checks what a reader would see: the page loads
# without a console message (the report has no script, so any message is a fault), it holds
# the expected number of plots, and every plot's SVG rendered with a non-zero size.
#   check_report.sh REPORT.html EXPECTED_PLOTS
# Exit 0: all good; 1: a check failed (each failure printed); 77: Chromium cannot start here
# (the caller skips, printing why).
set -uo pipefail
report="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
expected="$2"
browser="$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)"
[ -n "$browser" ] || { echo "check_report.sh: no chromium installed (Debian: chromium)"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# The checker page loads the report in a frame (same origin with --allow-file-access-from-files)
# and writes its findings into its own DOM, which --dump-dom prints once the page is done.
cat > "$work/check.html" <<HTML
<!DOCTYPE html><html><body><pre id="out">pending</pre>
<iframe id="f" src="file://$report" width="1200" height="900"></iframe>
<script>
const f = document.getElementById('f');
f.onload = () => {
  const out = [];
  try {
    const figures = f.contentDocument.querySelectorAll('figure.plot');
    out.push('figures ' + figures.length);
    figures.forEach(fig => {
      const svg = fig.querySelector('svg');
      const r = svg ? svg.getBoundingClientRect() : {width: 0, height: 0};
      out.push('plot ' + fig.dataset.file + ' ' + Math.round(r.width) + ' ' + Math.round(r.height));
    });
  } catch (e) { out.push('error ' + e); }
  document.getElementById('out').textContent = out.map(l => 'WISP' + 'CHECK ' + l).join('\n');
};
</script></body></html>
HTML
timeout 90 "$browser" --headless --no-sandbox --disable-gpu --no-first-run \
  --user-data-dir="$work/profile" --allow-file-access-from-files --enable-logging=stderr --v=0 \
  --virtual-time-budget=10000 --dump-dom "file://$work/check.html" >"$work/dom.html" 2>"$work/log.txt"
status=$?
if [ $status -ne 0 ] || ! grep -q '<pre id="out">' "$work/dom.html"; then
  echo "check_report.sh: chromium did not render the page (exit $status):"
  tail -n 5 "$work/log.txt"
  exit 77
fi
failures=0
results="$(grep -o 'WISPCHECK .*' "$work/dom.html" | sed -e 's/^WISPCHECK //' -e 's/<\/pre>.*//')"
echo "$results"
if grep -q "CONSOLE.*source: file://$report" "$work/log.txt"; then
  echo "FAIL: the report logged to the console:"
  grep "CONSOLE.*source: file://$report" "$work/log.txt"
  failures=$((failures + 1))
fi
found="$(echo "$results" | sed -n 's/^figures //p')"
if [ "$found" != "$expected" ]; then
  echo "FAIL: expected $expected plots, found ${found:-none}"
  failures=$((failures + 1))
fi
while read -r kind file width height; do
  [ "$kind" = plot ] || continue
  if [ "${width:-0}" -le 0 ] || [ "${height:-0}" -le 0 ]; then
    echo "FAIL: $file did not render (${width}x${height})"
    failures=$((failures + 1))
  fi
done <<< "$results"
if echo "$results" | grep -q '^error'; then failures=$((failures + 1)); fi
[ $failures -eq 0 ] && echo "ok: $found plots rendered, no console message"
[ $failures -eq 0 ]
