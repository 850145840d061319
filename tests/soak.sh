#!/usr/bin/env bash
# The soak run: the viewer under Xvfb at 1280x800, driven by its scripted input (`view
# --soak`: the camera orbits every frame; sliders moved, lessons opened and closed, panel
# modes switched, the fourth panel cycled and meshes swapped, one action every 20 frames)
# for SECONDS seconds, its resident memory (VmRSS) sampled every 5 s into OUT.
#
# It fails if the viewer stops before the end, or if its memory grows by more than
# LIMIT_MIB after the warm-up (the first WARMUP seconds): the largest sample after it,
# less the sample at its end.
#
# Not part of `cargo test` (it takes minutes). Usage:
#   bash tests/soak.sh [SECONDS=600] [BINARY=target/release/shadelab]
# with WARMUP (60), LIMIT_MIB (64) and OUT (target/soak/rss.csv) from the environment, and
# SHADELAB_SOAK_ACTIONS (indices into soak.rs's ACTIONS, for example 4,7) to take only
# those actions.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-600}"
binary="${2:-target/release/shadelab}"
warmup="${WARMUP:-60}"
limit_mib="${LIMIT_MIB:-64}"
out="${OUT:-target/soak/rss.csv}"
[ -x "$binary" ] || { echo "soak: $binary not found (cargo build --release)"; exit 2; }
[ "$seconds" -gt "$warmup" ] || { echo "soak: $seconds s is no longer than the warm-up ($warmup s)"; exit 2; }
mkdir -p "$(dirname "$out")"

home="$(mktemp -d)"
mkdir -m 700 "$home/runtime"
HOME="$home" XDG_RUNTIME_DIR="$home/runtime" xvfb-run -a -s "-screen 0 1280x800x24" \
  "$binary" view --soak >"$home/viewer.log" 2>&1 &
runner=$!
pid=""
trap 'kill "$pid" "$runner" 2>/dev/null || true' EXIT

# The viewer is xvfb-run's child (beside Xvfb): this run's, not another soak's.
for _ in $(seq 100); do
  pid="$(pgrep -P "$runner" -f -- "^$binary view --soak" || true)"
  [ -n "$pid" ] && [ -r "/proc/$pid/status" ] && break
  sleep 0.1
done
[ -n "$pid" ] || { echo "soak: the viewer did not start"; cat "$home/viewer.log"; exit 1; }

echo "seconds,rss_mib" >"$out"
start=$(date +%s)
while :; do
  now=$(( $(date +%s) - start ))
  rss_kib="$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)"
  if [ -z "$rss_kib" ]; then
    echo "soak: the viewer stopped after ${now} s"
    tail -20 "$home/viewer.log"
    exit 1
  fi
  awk -v t="$now" -v k="$rss_kib" 'BEGIN { printf "%d,%.1f\n", t, k / 1024 }' >>"$out"
  [ "$now" -ge "$seconds" ] && break
  sleep 5
done

awk -F, -v warmup="$warmup" -v limit="$limit_mib" '
  NR == 1 { next }
  { last = $2; if ($1 <= warmup) { base = $2 } else if ($2 > peak) { peak = $2 } }
  END {
    growth = peak - base
    printf "soak: %d samples; RSS %.1f MiB at %d s (after the warm-up), peak after it %.1f MiB, at the end %.1f MiB: growth %.1f MiB (limit %d)\n", NR - 1, base, warmup, peak, last, growth, limit
    exit (growth > limit)
  }' "$out"
