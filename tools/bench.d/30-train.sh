#!/usr/bin/env bash
# Training throughput: forward + backward of one minibatch of 32 through the
# default network (NDP head, T = 350, Panda) at 100x100x1 and 224x224x3, all
# cores, ours (tests/bench/train) beside PyTorch CPU (tools/peers/train_torch.py)
# with the same thread count, interleaved: HNDP_TRAIN_ROUNDS rounds (5) of ours,
# PyTorch, ours, PyTorch ..., each run HNDP_TRAIN_SECONDS long (5). PyTorch's
# throughput here varies up to ~3x from one process to the next (120-380
# images/s at 100x100x1, 2026-12-13), so one run, or the best of a few, gives a
# ratio that is mostly luck: reported are the median over rounds and the
# lowest-highest round, and the ratio as the median of the rounds' ratios.
# Rows: images/s (wall clock), images per CPU second (all threads; steadier
# when the machine is shared), and the share of the FMA peak (cpu_peak) that
# the convolutions' direct FLOPs per CPU second are. ratio = ours / peer.
# Env: HNDP_BUILD, HNDP_ROOT, HNDP_THREADS (default: nproc), HNDP_TRAIN_SECONDS,
# HNDP_TRAIN_ROUNDS.
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
threads="${HNDP_THREADS:-$(nproc)}"
seconds="${HNDP_TRAIN_SECONDS:-5}"
rounds="${HNDP_TRAIN_ROUNDS:-5}"
bench="$build/tests/bench/train/train_bench"
peak="$build/tests/bench/cpu/cpu_peak"
[[ -x "$bench" && -x "$peak" ]] || { echo "| train | (not built: $bench, $peak) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cut -d' ' -f1 /proc/loadavg >"$tmp/load_start"
"$peak" >"$tmp/peak.json"
for ((r = 0; r < rounds; ++r)); do
  for size in 100x100x1 224x224x3; do
    side=${size%%x*}
    channels=${size##*x}
    HNDP_THREADS="$threads" "$bench" --benchmark_filter="BM_TrainStep/$side/$channels/" \
      --benchmark_min_time="$seconds" --benchmark_format=json >"$tmp/ours_${size}_$r.json" \
      2>/dev/null || echo '{}' >"$tmp/ours_${size}_$r.json"
    /usr/bin/python3 "$root/tools/peers/train_torch.py" --size "$size" --threads "$threads" \
      --seconds "$seconds" 2>/dev/null >"$tmp/torch_${size}_$r.json" || echo '{}' >"$tmp/torch_${size}_$r.json"
  done
done
cut -d' ' -f1 /proc/loadavg >"$tmp/load_end"
/usr/bin/python3 - "$tmp" "$threads" "$rounds" <<'PY'
import json, sys
import numpy as np
tmp, threads, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
peak = json.load(open(f"{tmp}/peak.json"))
load = [open(f"{tmp}/load_{w}").read().strip() for w in ("start", "end")]
fma = {k.split("_")[0]: v for k, v in peak.items() if k.endswith("_gflops")}
best_peak = max(fma.values())
print(f"CPU: {peak['cpu']}, {peak['cores']} cores; FMA peak per core (cpu_peak) " +
      ", ".join(f"{k} {v:.0f}" for k, v in fma.items()) +
      f" GFLOP/s; load average {load[0]} -> {load[1]}")
print()

def ours(size, r):
    try:
        b = json.load(open(f"{tmp}/ours_{size}_{r}.json"))["benchmarks"]
        return next(x for x in b if x.get("run_type", "iteration") == "iteration")
    except (OSError, ValueError, KeyError, StopIteration):
        return None

def peer(size, r):
    try:
        d = json.load(open(f"{tmp}/torch_{size}_{r}.json"))
        return d if d.get("images_per_s") else None
    except (OSError, ValueError):
        return None

def spread(v):
    return f"{np.median(v):.1f} [{min(v):.1f}-{max(v):.1f}]"

print(f"| train fwd+bwd, batch 32, {threads} threads, {rounds} rounds interleaved, median [lowest-highest] "
      f"| ours | peer | ours/peer |")
print("|---|---|---|---|")
for size in ("100x100x1", "224x224x3"):
    o = [ours(size, r) for r in range(rounds)]
    p = [peer(size, r) for r in range(rounds)]
    ok = [x for x in o if x]
    if not ok:
        print(f"| {size} | (no result) | | |")
        continue
    name = next((x["peer"] for x in p if x), "pytorch (failed)")
    print(f"| {size} GEMM kernel (measured at start-up) | {ok[0]['label'].split()[-1]} | | |")
    gflop = ok[0]["gflop_per_image"]
    for key, what in (("images_per_s", "images/s"), ("images_per_cpu_s", "images per CPU s")):
        mine = [x[key] for x in ok]
        theirs = [x[key] for x in p if x]
        ratios = [a[key] / b[key] for a, b in zip(o, p) if a and b]
        if theirs:
            print(f"| {size} {what} vs {name} | {spread(mine)} | {spread(theirs)} | "
                  f"{np.median(ratios):.2f} [{min(ratios):.2f}-{max(ratios):.2f}] |")
        else:
            print(f"| {size} {what} | {spread(mine)} | (failed) | |")
    mine = np.median([x["images_per_cpu_s"] for x in ok]) * gflop
    line = f"| {size} conv GFLOP/s per core ({gflop:.3f} GFLOP/image), share of the {best_peak:.0f} peak | " \
           f"{mine:.0f}, {mine / best_peak:.0%} |"
    theirs = [x["images_per_cpu_s"] for x in p if x]
    if theirs:
        t = np.median(theirs) * gflop
        line += f" {t:.0f}, {t / best_peak:.0%} | |"
    else:
        line += " | |"
    print(line)
PY
