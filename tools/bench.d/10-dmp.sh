#!/usr/bin/env bash
# DMP rollout 350 points x 7 DoF, N = 10 (tests/bench/dmp) beside the NDP
# reference loop in PyTorch (tools/peers/ndp_rollout.py, one thread), and one
# region's Ceres fit. ratio = peer / ours (> 1: we are faster). Median thread CPU
# times (steadier than wall clock on this shared machine), for ours and the peer.
# Env: HNDP_BUILD, HNDP_ROOT.
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
bench="$build/tests/bench/dmp/dmp_bench"
fitbench="$build/tests/bench/dmp/dmp_fit_bench"
[[ -x "$bench" ]] || { echo "| dmp | (not built: $bench) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bench" --benchmark_repetitions=5 --benchmark_min_time=0.2 --benchmark_format=json \
  >"$tmp/ours.json" 2>/dev/null
if [[ -x "$fitbench" ]]; then
  "$fitbench" --benchmark_repetitions=3 --benchmark_format=json >"$tmp/fit.json" 2>/dev/null \
    || echo '{"benchmarks": []}' >"$tmp/fit.json"
else
  echo '{"benchmarks": []}' >"$tmp/fit.json"
fi
/usr/bin/python3 "$root/tools/peers/ndp_rollout.py" --runs 100 >"$tmp/peer.json" 2>/dev/null \
  || echo '{}' >"$tmp/peer.json"
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
def medians(path):
    out = {}
    for b in json.load(open(path)).get("benchmarks", []):
        if b.get("aggregate_name") != "median":
            continue
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b["time_unit"]]
        name = b["run_name"] + (" " + b["label"] if b.get("label") else "")
        out[name] = b["cpu_time"] * scale
    return out
ours = medians(f"{tmp}/ours.json")
fit = medians(f"{tmp}/fit.json")
peer = json.load(open(f"{tmp}/peer.json")).get("median_us")
def fmt(us):
    return f"{us:.2f} µs" if us < 1000 else f"{us / 1000:.2f} ms"
print("| DMP rollout 350x7, N=10 (one thread) | ours | peer: NDP loop, PyTorch | peer/ours |")
print("|---|---|---|---|")
rows = [("response map, float, positions", "BM_ResponseMap/float/positions"),
        ("response map, double, positions", "BM_ResponseMap/double/positions"),
        ("response map, float, pos+vel+acc", "BM_ResponseMap/float/pos_vel_acc"),
        ("response map, float, backward (VJP)", "BM_ResponseMap/float/backward_positions"),
        ("step integrator (oracle), double", "BM_StepIntegrator/double/positions")]
for what, key in rows:
    o = ours.get(key)
    if o is None:
        continue
    p = fmt(peer) if peer else "n/a"
    r = f"{peer / o:.0f}x" if peer else ""
    print(f"| {what} | {fmt(o)} | {p} | {r} |")
if "BM_ResponseMap/float/build" in ours:
    print(f"| response map build (once per model load) | {fmt(ours['BM_ResponseMap/float/build'])} | | |")
for name, us in fit.items():
    print(f"| Ceres fit of one region, 7 DoF T=350 N=10 ({name.split(' ', 1)[-1]}) | {fmt(us)} | | |")
PY
