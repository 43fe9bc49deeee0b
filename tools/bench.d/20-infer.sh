#!/usr/bin/env bash
# Inference of the default network (224x224x3 and 100x100x1, one thread): ours
# (infer_bench --latency) beside PyTorch and OpenCV DNN on the same weights and
# input, interleaved: HNDP_INFER_ROUNDS rounds (5) of ours, PyTorch, OpenCV with
# HNDP_INFER_RUNS inferences each (200), so that a change in the machine's load
# hits every program alike. Reported (docs/KERNELS.md "Performance"):
# - the CPU, its load average, and one core's measured FMA peak (cpu_peak);
# - p50 as the median over rounds of each round's p50 [lowest - highest round],
#   p99, p99.9 and max pooled over all runs; wall clock and thread CPU time
#   (the CPU time excludes the time other processes had the core);
# - the share of runs switched out (context switch during the inference), the
#   CPU-time p99/p50 of the runs that were not (what is left of the tail is
#   ours, not the machine's), and the page faults per inference;
# - GFLOP/s = the net's direct-convolution FLOPs / p50 CPU, as a fraction of the
#   FMA peak; for ours also the FLOPs actually executed (Winograd layers do fewer);
# - ratio = peer p50 / ours p50 (> 1: we are faster), median of the rounds'
#   ratios [lowest - highest].
# Env: HNDP_BUILD, HNDP_ROOT, HNDP_INFER_RUNS, HNDP_INFER_ROUNDS, HNDP_INFER_OPENCV (1).
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
runs="${HNDP_INFER_RUNS:-200}"
rounds="${HNDP_INFER_ROUNDS:-5}"
opencv="${HNDP_INFER_OPENCV:-1}"
bench="$build/tests/bench/infer/infer_bench"
peak="$build/tests/bench/cpu/cpu_peak"
[[ -x "$bench" && -x "$peak" ]] || { echo "| infer | (not built: $bench, $peak) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cut -d' ' -f1 /proc/loadavg >"$tmp/load_start"
"$peak" >"$tmp/peak.json"
"$bench" --export "$tmp" >/dev/null
peers=(torch)
[[ "$opencv" == 1 ]] && peers+=(opencv)
for ((r = 0; r < rounds; ++r)); do
  for net in 224x224x3 100x100x1; do
    "$bench" --latency "$runs" "$net" >"$tmp/ours_${net}_$r.json"
    for p in "${peers[@]}"; do
      script="$root/tools/peers/infer_torch.py"
      [[ $p == opencv ]] && script="$root/tools/peers/infer_opencv_dnn.py"
      /usr/bin/python3 "$script" "$tmp/net_$net" --runs "$runs" \
        2>/dev/null >"$tmp/${p}_${net}_$r.json" || echo '{}' >"$tmp/${p}_${net}_$r.json"
    done
  done
done
cut -d' ' -f1 /proc/loadavg >"$tmp/load_end"
/usr/bin/python3 - "$tmp" "$rounds" "${peers[@]}" <<'PY'
import json, sys
import numpy as np
tmp, rounds, peers = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
peak = json.load(open(f"{tmp}/peak.json"))
load = [open(f"{tmp}/load_{w}").read().strip() for w in ("start", "end")]
fma = {k.split("_")[0]: v for k, v in peak.items() if k.endswith("_gflops")}
best_peak = max(fma.values())
print(f"CPU: {peak['cpu']}, {peak['cores']} cores, L2 {peak.get('l2_bytes', 0) >> 10} KiB; "
      f"FMA peak per core (cpu_peak) " + ", ".join(f"{k} {v:.0f}" for k, v in fma.items()) +
      f" GFLOP/s; load average {load[0]} -> {load[1]}")
print()

def load_runs(name, net):
    out = []
    for r in range(rounds):
        try:
            d = json.load(open(f"{tmp}/{name}_{net}_{r}.json"))
        except (OSError, ValueError):
            d = {}
        out.append(d if "wall_ms" in d else None)
    return out

def summary(rs):
    ok = [d for d in rs if d]
    if not ok:
        return None
    s = {"name": ok[0]["peer"], "gflop": ok[0].get("gflop"), "exec": ok[0].get("gflop_executed"),
         "kernels": ok[0].get("kernels")}
    for key in ("wall_ms", "cpu_ms"):
        pooled = np.concatenate([d[key] for d in ok])
        p50s = [float(np.median(d[key])) for d in ok]
        s[key] = {"p50": float(np.median(p50s)), "lo": min(p50s), "hi": max(p50s),
                  "p99": float(np.percentile(pooled, 99)), "p999": float(np.percentile(pooled, 99.9)),
                  "max": float(pooled.max()), "p50_pooled": float(np.median(pooled))}
    s["switched"] = float(np.mean(np.concatenate([d["switches"] for d in ok]) > 0))
    # The CPU-time tail of the runs nobody else interrupted: what is left is ours.
    calm = np.concatenate([np.array(d["cpu_ms"])[np.array(d["switches"]) == 0] for d in ok])
    s["calm"] = (len(calm), float(np.percentile(calm, 99) / np.median(calm)) if len(calm) >= 20 else None)
    s["faults"] = float(np.mean(np.concatenate([d["faults"] for d in ok])))
    s["runs"] = sum(len(d["wall_ms"]) for d in ok)
    s["rounds"] = len(ok)
    return s

def fmt(t):
    return (f"{t['p50']:.2f} [{t['lo']:.2f}-{t['hi']:.2f}] / {t['p99']:.2f} / {t['p999']:.2f} / "
            f"{t['max']:.2f}")

print("| infer (one thread), interleaved | ours | peer | peer/ours |")
print("|---|---|---|---|")
for net in ("224x224x3", "100x100x1"):
    o_runs = load_runs("ours", net)
    o = summary(o_runs)
    if not o:
        print(f"| {net} | (no result) | | |")
        continue
    print(f"| {net} kernels, runs x rounds | {o['kernels']}, {o['runs'] // o['rounds']} x {o['rounds']} | | |")
    print(f"| {net} GFLOP direct / executed by ours | {o['gflop']:.3f} / {o['exec']:.3f} | | |")
    cpu50 = o["cpu_ms"]["p50"]
    print(f"| {net} ours GFLOP/s direct (executed), share of the {best_peak:.0f} GFLOP/s peak | "
          f"{o['gflop'] / cpu50 * 1e3:.0f} ({o['exec'] / cpu50 * 1e3:.0f}), "
          f"{o['gflop'] / cpu50 * 1e3 / best_peak:.0%} ({o['exec'] / cpu50 * 1e3 / best_peak:.0%}) | | |")
    for peer in peers:
        p_runs = load_runs(peer, net)
        p = summary(p_runs)
        if not p:
            print(f"| {net} {peer} | | (failed) | |")
            continue
        name = p["name"]
        for key, what in (("wall_ms", "wall"), ("cpu_ms", "CPU")):
            ratios = [pr and orr and np.median(pr[key]) / np.median(orr[key])
                      for pr, orr in zip(p_runs, o_runs)]
            ratios = [x for x in ratios if x]
            print(f"| {net} {what} ms p50 [rounds] / p99 / p99.9 / max vs {name} | {fmt(o[key])} | "
                  f"{fmt(p[key])} | {np.median(ratios):.2f} [{min(ratios):.2f}-{max(ratios):.2f}] |")
            print(f"| {net} {what} p99/p50, p99.9/p50 vs {name} | "
                  f"{o[key]['p99'] / o[key]['p50_pooled']:.2f}, {o[key]['p999'] / o[key]['p50_pooled']:.2f} | "
                  f"{p[key]['p99'] / p[key]['p50_pooled']:.2f}, {p[key]['p999'] / p[key]['p50_pooled']:.2f} | |")
        print(f"| {net} runs switched out, faults per run vs {name} | {o['switched']:.0%}, {o['faults']:.2f} | "
              f"{p['switched']:.0%}, {p['faults']:.2f} | |")
        calm = lambda c: f"{c[1]:.2f} ({c[0]} runs)" if c[1] else f"({c[0]} runs)"
        print(f"| {net} CPU p99/p50 of the runs not switched out vs {name} | {calm(o['calm'])} | "
              f"{calm(p['calm'])} | |")
        print(f"| {net} GFLOP/s direct, share of peak vs {name} | {o['gflop'] / cpu50 * 1e3:.0f}, "
              f"{o['gflop'] / cpu50 * 1e3 / best_peak:.0%} | {p['gflop'] / p['cpu_ms']['p50'] * 1e3:.0f}, "
              f"{p['gflop'] / p['cpu_ms']['p50'] * 1e3 / best_peak:.0%} | |")
        err = max(d.get("output_err", 0) for d in p_runs if d)
        print(f"| {net} output max rel. diff, {name} vs ours | | {err:.1e} | |")
PY
