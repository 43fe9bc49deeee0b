#!/usr/bin/env bash
# H-NDP end to end: wall time of a full 5-round scooping run at 100x100 input
# with the paper's network (conv 64/32/32, FC 40-40, NDP head), every training
# location, 1 observation per region and round, 4 epochs per round. No peer
# (the paper reports "about 2 hours" on its hardware, a different budget).
# Env: HNDP_BUILD, HNDP_ROOT.
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
hndp="$build/tools/hndp/hndp"
[[ -x "$hndp" ]] || { echo "| hndp train | (not built: $hndp) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/cfg.json" <<'JSON'
{"budget": "small", "rounds": 5, "epochs": 4, "image": 100,
 "convs": [[64, 7, 2], [32, 5, 1], [32, 5, 1]]}
JSON
start=$(date +%s.%N)
"$hndp" train --task scoop --config "$tmp/cfg.json" --out "$tmp/m.hndp" >"$tmp/log.txt" 2>/dev/null
end=$(date +%s.%N)
succ=$(grep -o 'round 5/5:.*train success [0-9]*/[0-9]*' "$tmp/log.txt" | grep -o '[0-9]*/[0-9]*$' || echo "?")
printf '| H-NDP scoop 5 rounds @100x100, wall [s] (final train success %s) | %.0f | n/a | n/a |\n' \
  "$succ" "$(echo "$end - $start" | bc)"
