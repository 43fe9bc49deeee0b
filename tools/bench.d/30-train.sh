#!/usr/bin/env bash
# Training throughput: forward + backward of one minibatch of 32 through the
# default network (NDP head, T = 350, Panda) at 100x100x1 and 224x224x3, all
# cores, ours (tests/bench/train) beside PyTorch CPU (tools/peers/train_torch.py)
# with the same thread count. Rows: images/s (wall clock) and images per CPU
# second (steadier on a shared machine). ratio = ours / peer (> 1: we are faster).
# Env: HNDP_BUILD, HNDP_ROOT, HNDP_THREADS (default: nproc), HNDP_TRAIN_SECONDS (6).
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
threads="${HNDP_THREADS:-$(nproc)}"
seconds="${HNDP_TRAIN_SECONDS:-6}"
bench="$build/tests/bench/train/train_bench"
[[ -x "$bench" ]] || { echo "| train | (not built: $bench) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
HNDP_THREADS="$threads" "$bench" --benchmark_min_time="$seconds" --benchmark_format=json \
  >"$tmp/ours.json" 2>/dev/null
for size in 100x100x1 224x224x3; do
  /usr/bin/python3 "$root/tools/peers/train_torch.py" --size "$size" --threads "$threads" \
    --seconds "$seconds" 2>/dev/null >"$tmp/torch_$size.json" || echo '{}' >"$tmp/torch_$size.json"
done
/usr/bin/python3 - "$tmp" "$threads" <<'PY'
import json, sys
tmp, threads = sys.argv[1], sys.argv[2]
ours = {b["label"]: b for b in json.load(open(f"{tmp}/ours.json"))["benchmarks"]}
print(f"| train fwd+bwd, batch 32, {threads} threads | ours | peer | ours/peer |")
print("|---|---|---|---|")
for size in ("100x100x1", "224x224x3"):
    o = ours.get(size)
    p = json.loads(open(f"{tmp}/torch_{size}.json").read() or "{}")
    if not o:
        print(f"| {size} | (no result) | | |")
        continue
    name = p.get("peer", "pytorch (failed)")
    for key, what in (("images_per_s", "images/s"), ("images_per_cpu_s", "images per CPU s")):
        mine = o[key]
        theirs = p.get(key)
        if theirs:
            print(f"| {size} {what} vs {name} | {mine:.1f} | {theirs:.1f} | {mine / theirs:.2f} |")
        else:
            print(f"| {size} {what} | {mine:.1f} | (failed) | |")
PY
