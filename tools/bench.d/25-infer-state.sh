#!/usr/bin/env bash
# One RL policy decision (tests/bench/infer/state_infer_bench): Policy::InferState
# on the paper's state network (33 values, 2 x 100 tanh, NDP T = 5 x l = 8,
# plan-chunk check), fast and reference kernels, beside the same decision in
# PyTorch the NDP code's way (tools/peers/infer_state_torch.py: nn.Linear +
# tanh, Python Euler loop), which also checks our plan. Median thread CPU
# times, one thread. ratio = peer / ours (> 1: we are faster). Env: HNDP_BUILD, HNDP_ROOT.
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
bench="$build/tests/bench/infer/state_infer_bench"
[[ -x "$bench" ]] || { echo "| infer state | (not built: $bench) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bench" --export "$tmp/net.json"
"$bench" --benchmark_format=json >"$tmp/ours.json" 2>/dev/null
/usr/bin/python3 "$root/tools/peers/infer_state_torch.py" "$tmp/net.json" --runs 1000 \
  >"$tmp/peer.json" 2>/dev/null || echo '{}' >"$tmp/peer.json"
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
ours = {}
for b in json.load(open(f"{tmp}/ours.json"))["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
    ours[b["label"]] = b["cpu_time"] * scale
peer = json.load(open(f"{tmp}/peer.json"))
p = peer.get("median_us")
print("| RL policy decision, 33 -> 2x100 tanh -> NDP 7x6, T=5 l=8 (one thread) | ours | "
      "peer: PyTorch, NDP code's loop | peer/ours |")
print("|---|---|---|---|")
for label, us in ours.items():
    kind = "reference kernels" if label == "reference" else f"{label} kernels"
    print(f"| InferState, {kind}, CPU µs | {us:.2f} | {p:.0f} | {p / us:.0f}x |" if p else
          f"| InferState, {kind}, CPU µs | {us:.2f} | n/a | |")
if "max_abs_err" in peer:
    print(f"| peer's plan vs ours, max abs error [rad] | | {peer['max_abs_err']:.1e} | |")
PY
