#!/usr/bin/env bash
# PPO update throughput: one full update (GAE, 10 epochs x minibatches of
# forward + backward of the 2 x 100 tanh policy and value nets, gradient-norm
# clipping, Adam) on a synthetic 10 envs x 50 steps rollout, observation 32,
# 7 actions; PPO (500 transitions, minibatches of 15) and NDP-PPO (100 five-step
# DMP-plan decisions, minibatches of 16). Ours (tests/bench/rl, one thread)
# beside the PyTorch peer (tools/peers/ppo_torch.py bench, one thread, the
# same formulas), run interleaved ours, peer, ours, peer, ... HNDP_RL_ROUNDS
# times (5) in this one run; each row is the median of the per-round ratios
# ours / peer (> 1: we are faster) of samples (transitions x epochs) per
# second, wall clock and per CPU second of the timed thread/process.
# Env: HNDP_BUILD, HNDP_ROOT, HNDP_RL_ROUNDS (5), HNDP_RL_SECONDS (2).
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
rounds="${HNDP_RL_ROUNDS:-5}"
seconds="${HNDP_RL_SECONDS:-2}"
bench="$build/tests/bench/rl/ppo_update_bench"
[[ -x "$bench" ]] || { echo "| rl ppo update | (not built: $bench) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for ((i = 0; i < rounds; ++i)); do
  for kind in ppo ndp; do
    arg=$([[ $kind == ppo ]] && echo 0 || echo 1)
    "$bench" --benchmark_filter="BM_PpoUpdate/$arg/" --benchmark_min_time="$seconds" \
      --benchmark_format=json >"$tmp/ours_${kind}_$i.json" 2>/dev/null \
      || echo '{"benchmarks": []}' >"$tmp/ours_${kind}_$i.json"
    /usr/bin/python3 "$root/tools/peers/ppo_torch.py" bench --kind "$kind" --threads 1 \
      --seconds "$seconds" >"$tmp/peer_${kind}_$i.json" 2>/dev/null \
      || echo '{}' >"$tmp/peer_${kind}_$i.json"
  done
done
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)
/usr/bin/python3 - "$tmp" "$rounds" "$cpu" <<'PY'
import json, statistics, sys
tmp, rounds, cpu = sys.argv[1], int(sys.argv[2]), sys.argv[3]
print(f"| PPO update samples/s, 1 thread, {cpu}, median of {rounds} interleaved rounds "
      "| ours | peer | ours/peer |")
print("|---|---|---|---|")
for kind, what in (("ppo", "PPO 500 x 10 epochs, mb 15"), ("ndp", "NDP-PPO 100 x 10 epochs, mb 16")):
    rows = {"samples_per_s": [], "samples_per_cpu_s": []}
    peer_name = "pytorch (failed)"
    for i in range(rounds):
        bs = json.load(open(f"{tmp}/ours_{kind}_{i}.json")).get("benchmarks", [])
        p = json.loads(open(f"{tmp}/peer_{kind}_{i}.json").read() or "{}")
        if not bs or not p.get("samples_per_s"):
            continue
        peer_name = p["peer"]
        for key in rows:
            rows[key].append((bs[0][key], p[key]))
    for key, unit in (("samples_per_s", "samples/s"), ("samples_per_cpu_s", "samples per CPU s")):
        r = rows[key]
        if not r:
            print(f"| {what} {unit} | (no result) | | |")
            continue
        ours = statistics.median(o for o, _ in r)
        peer = statistics.median(q for _, q in r)
        ratio = statistics.median(o / q for o, q in r)
        print(f"| {what} {unit} vs {peer_name} | {ours:.0f} | {peer:.0f} | {ratio:.2f} |")
PY
