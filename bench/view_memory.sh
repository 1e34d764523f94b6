#!/usr/bin/env bash
# The live window's memory over a long run: `alm view` of the two-joint arm at full speed (no
# pacing) for SIM simulated seconds (default 3600: an hour at 1 kHz, 1,200 trials), under xvfb-run
# with Mesa's software renderer. Samples the process's resident memory every second and prints it
# against the simulated time reached (from the run's steps.csv), then the peak.
#   bench/view_memory.sh [ALM_BINARY] [SIM] [OUT_DIR]
set -euo pipefail
alm=${1:-build/release/app/alm}
sim=${2:-3600}
out=${3:-$(mktemp -d)}
here=$(cd "$(dirname "$0")/.." && pwd)
trials=$(( (sim + 2) / 3 ))  # the movement takes 3 s
mkdir -p "$out"
rm -rf "$out/view"
xvfb-run -a -s '-screen 0 1600x1000x24' "$alm" view "$here/configs/arm2.toml" --speed 0 --out "$out/view" \
  --screenshot "$out/view.png" --after "$sim" --set max_trials="$trials" --set arm.nmse_threshold=1e-12 \
  > "$out/view.log" 2>&1 &
runner=$!
pid=""
for _ in $(seq 100); do pid=$(pgrep -f -n -- "view $here/configs/arm2.toml --speed 0 --out $out/view" | grep -v "^$runner\$" | head -1 || true); [ -n "$pid" ] && [ "$pid" != "$runner" ] && break; sleep 0.1; done
echo "wall_s,rss_mib,steps_recorded"
start=$(date +%s)
peak=0
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo 0)
  hwm=$(awk '/VmHWM/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo 0)
  [ "${hwm:-0}" -gt "$peak" ] && peak=$hwm
  steps=$( [ -f "$out/view/steps.csv" ] && wc -l < "$out/view/steps.csv" || echo 0)
  echo "$(( $(date +%s) - start )),$(( ${rss:-0} / 1024 )),$steps"
  sleep 1
done
wait "$runner" || true
tail -2 "$out/view.log"
echo "peak resident memory: $(( peak / 1024 )) MiB"
