#!/usr/bin/env bash
# Inference of the default network (224x224x3 and 100x100x1, one thread): ours
# (tests/bench/infer) beside PyTorch and OpenCV DNN on the same weights/input.
# Rows: latency p50/p99 (wall clock and thread CPU time; the CPU time is the
# steadier number on a shared machine), p99/p50, GFLOP/s. ratio = peer / ours
# (> 1: we are faster). GFLOP/s = the net's direct-convolution FLOPs / time (our Winograd
# layers do fewer). Env: HNDP_BUILD, HNDP_ROOT, HNDP_INFER_RUNS (500).
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
runs="${HNDP_INFER_RUNS:-500}"
bench="$build/tests/bench/infer/infer_bench"
[[ -x "$bench" ]] || { echo "| infer | (not built: $bench) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bench" --export "$tmp" >/dev/null
"$bench" --runs "$runs" --benchmark_filter=BM_Infer \
  --benchmark_format=json >"$tmp/ours.json" 2>/dev/null
for net in 224x224x3 100x100x1; do
  /usr/bin/python3 "$root/tools/peers/infer_torch.py" "$tmp/net_$net" --runs "$runs" \
    2>/dev/null >"$tmp/torch_$net.json" || echo '{}' >"$tmp/torch_$net.json"
  /usr/bin/python3 "$root/tools/peers/infer_opencv_dnn.py" "$tmp/net_$net" --runs "$runs" \
    2>/dev/null >"$tmp/opencv_$net.json" || echo '{}' >"$tmp/opencv_$net.json"
done
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
ours = {}
for b in json.load(open(f"{tmp}/ours.json"))["benchmarks"]:
    if b.get("run_type") != "aggregate":
        continue
    net = b["label"].split()[0]
    scale = {"ms": 1.0, "us": 1e-3, "ns": 1e-6}[b["time_unit"]]
    d = ours.setdefault(net, {"isa": b["label"].split()[1]})
    d[b["aggregate_name"]] = b["real_time"] * scale
    d["cpu_" + b["aggregate_name"]] = b["cpu_time"] * scale
print("| infer (one thread) | ours | peer | peer/ours |")
print("|---|---|---|---|")
for net in ("224x224x3", "100x100x1"):
    o = ours.get(net)
    peers = [json.loads(open(f"{tmp}/{p}_{net}.json").read() or "{}") for p in ("torch", "opencv")]
    if not o:
        print(f"| {net} | (no result) | | |")
        continue
    gflop = next((p["gflop"] for p in peers if "gflop" in p), None)
    for p in peers:
        if "p50_ms" not in p:
            print(f"| {net} peer | | (failed) | |")
            continue
        name = p["peer"]
        err = p.get("output_err")
        for key, what in (("p50", "p50 wall ms"), ("p99", "p99 wall ms"),
                          ("cpu_p50", "p50 CPU ms"), ("cpu_p99", "p99 CPU ms")):
            mine, theirs = o[key], p[key + "_ms"]
            print(f"| {net} {what} vs {name} | {mine:.2f} | {theirs:.2f} | {theirs / mine:.2f} |")
        print(f"| {net} p99/p50 wall (CPU) vs {name} | {o['p99'] / o['p50']:.2f} "
              f"({o['cpu_p99'] / o['cpu_p50']:.2f}) | {p['p99_ms'] / p['p50_ms']:.2f} "
              f"({p['cpu_p99_ms'] / p['cpu_p50_ms']:.2f}) | |")
        if gflop:
            print(f"| {net} GFLOP/s ({gflop:.3f} GFLOP / p50 CPU) vs {name} | {gflop / o['cpu_p50'] * 1e3:.0f} | "
                  f"{gflop / p['cpu_p50_ms'] * 1e3:.0f} | |")
        print(f"| {net} output max rel. diff, {name} vs ours | | {err:.1e} | |")
    print(f"| {net} kernels | {o['isa']} | | |")
PY
