#!/usr/bin/env bash
# Training throughput: forward + backward of one minibatch of 32 through the
# default network (NDP head, T = 350, Panda) at 100x100x1 and 224x224x3, all
# cores, ours (tests/bench/train) beside PyTorch CPU (tools/peers/train_torch.py)
# with the same thread count. Rows: images/s (wall clock) and images per CPU
# second (steadier on a shared machine). ratio = ours / peer (> 1: we are faster).
# Each side is run HNDP_TRAIN_RUNS times (3) and its best run is reported: PyTorch's
# throughput here varies ~3x from one process to the next (120-380 images/s at
# 100x100x1, 2026-12-13), so a single run gives a ratio that is mostly luck.
# Env: HNDP_BUILD, HNDP_ROOT, HNDP_THREADS (default: nproc), HNDP_TRAIN_SECONDS (6),
# HNDP_TRAIN_RUNS (3).
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
threads="${HNDP_THREADS:-$(nproc)}"
seconds="${HNDP_TRAIN_SECONDS:-6}"
runs="${HNDP_TRAIN_RUNS:-3}"
bench="$build/tests/bench/train/train_bench"
[[ -x "$bench" ]] || { echo "| train | (not built: $bench) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
HNDP_THREADS="$threads" "$bench" --benchmark_min_time="$seconds" --benchmark_format=json \
  --benchmark_repetitions="$runs" >"$tmp/ours.json" 2>/dev/null
for size in 100x100x1 224x224x3; do
  for ((i = 0; i < runs; ++i)); do
    /usr/bin/python3 "$root/tools/peers/train_torch.py" --size "$size" --threads "$threads" \
      --seconds "$seconds" 2>/dev/null >"$tmp/torch_${size}_$i.json" || echo '{}' >"$tmp/torch_${size}_$i.json"
  done
done
/usr/bin/python3 - "$tmp" "$threads" "$runs" <<'PY'
import json, sys
tmp, threads, runs = sys.argv[1], sys.argv[2], int(sys.argv[3])
def best(results):  # the run with the most images/s
    results = [r for r in results if r.get("images_per_s")]
    return max(results, key=lambda r: r["images_per_s"]) if results else {}
ours = {}
for b in json.load(open(f"{tmp}/ours.json"))["benchmarks"]:
    if b.get("run_type", "iteration") == "iteration":
        ours.setdefault(b["label"], []).append(b)
ours = {k: best(v) for k, v in ours.items()}
print(f"| train fwd+bwd, batch 32, {threads} threads, best of {runs} | ours | peer | ours/peer |")
print("|---|---|---|---|")
for size in ("100x100x1", "224x224x3"):
    o = ours.get(size)
    p = best([json.loads(open(f"{tmp}/torch_{size}_{i}.json").read() or "{}") for i in range(runs)])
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
