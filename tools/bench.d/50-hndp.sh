#!/usr/bin/env bash
# H-NDP end to end: wall time of a full 5-round scooping run at 100x100 input
# with the paper's network (conv 64/32/32, FC 40-40, NDP head), otherwise the
# small budget (docs/HNDP.md: 1000 pretraining scenes, 60 epochs per round, 4
# new observations per region and round), then the model on the 10 held-out
# bowl locations x 3 scenes. No peer for the whole run (the paper reports
# "about 2 hours" on its hardware, a different budget); 30-train.sh compares
# the per-image training cost with PyTorch.
# Env: HNDP_BUILD, HNDP_ROOT.
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
hndp="$build/tools/hndp/hndp"
[[ -x "$hndp" ]] || { echo "| hndp train | (not built: $hndp) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/cfg.json" <<'JSON'
{"budget": "small", "image": 100, "convs": [[64, 7, 2], [32, 5, 1], [32, 5, 1]]}
JSON
start=$(date +%s.%N)
"$hndp" train --task scoop --config "$tmp/cfg.json" --out "$tmp/m.hndp" >"$tmp/log.txt" 2>/dev/null
end=$(date +%s.%N)
succ=$(grep -o 'round 5/5:.*train success [0-9]*/[0-9]*' "$tmp/log.txt" | grep -o '[0-9]*/[0-9]*$' || echo "?")
"$hndp" eval --task scoop --model "$tmp/m.hndp" --split test --trials 3 >"$tmp/eval.txt" 2>&1 || true
test=$(grep -o 'test: [0-9]*/[0-9]*' "$tmp/eval.txt" | grep -o '[0-9]*/[0-9]*' || echo "?")
printf '| H-NDP scoop 5 rounds @100x100, wall [s] (train success %s in round 5, held-out %s) | %.0f | n/a | n/a |\n' \
  "$succ" "$test" "$(echo "$end - $start" | bc)"
