#!/usr/bin/env bash
# RL training throughput end to end, one thread: env steps per CPU second of
# the whole training loop (rollout collection with the policy, the
# normalisers and Env::Step in MuJoCo, then the PPO update) for PPO and
# NDP-PPO on each task and of one H-NDP iteration on throw
# (tests/bench/rl/rl_train_bench), beside raw mj_step x 5
# on the same model (rl_env_bench's BM_RawMjStep: the physics alone, the
# limit). Run interleaved ours, limit, ours, limit ... HNDP_RL_ROUNDS times
# (3); each row is the median over rounds; ratio = ours / limit.
# Env: HNDP_BUILD, HNDP_ROOT, HNDP_RL_ROUNDS (3), HNDP_RL_SECONDS (2).
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
rounds="${HNDP_RL_ROUNDS:-3}"
seconds="${HNDP_RL_SECONDS:-2}"
train="$build/tests/bench/rl/rl_train_bench"
raw="$build/tests/bench/rl/rl_env_bench"
for b in "$train" "$raw"; do
  [[ -x "$b" ]] || { echo "| rl train loop | (not built: $b) | | |"; exit 0; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for r in $(seq 1 "$rounds"); do
  "$train" --benchmark_min_time="$seconds" --benchmark_format=json >"$tmp/train$r.json" 2>/dev/null
  "$raw" --benchmark_filter=BM_RawMjStep --benchmark_min_time="$seconds" \
    --benchmark_format=json >"$tmp/raw$r.json" 2>/dev/null
done
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)
/usr/bin/python3 - "$tmp" "$rounds" "$cpu" <<'PY'
import json, statistics, sys
tmp, rounds, cpu = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def rates(name):
    out = {}
    for r in range(1, rounds + 1):
        for b in json.load(open(f"{tmp}/{name}{r}.json"))["benchmarks"]:
            out.setdefault(b["name"], []).append(b["env_steps_per_s"])
    return out
train, raw = rates("train"), rates("raw")
print(f"| RL training loop, env steps per CPU second, 1 thread ({cpu}), median of {rounds} | ours (collect + PPO update) | limit (raw mj_step x 5) | ours/limit |")
print("|---|---|---|---|")
def row(label, ours, limit):
    if not ours or not limit:
        print(f"| {label} | (no result) | | |")
        return
    ratios = [o / l for o, l in zip(ours, limit)]
    print(f"| {label} | {statistics.median(ours):,.0f} | {statistics.median(limit):,.0f} | {statistics.median(ratios):.2f} |")
for task in ("throw", "pick", "catch"):
    for method in ("ppo", "ndp"):
        row(f"{task} {method}", train.get(f"BM_TrainLoop/{task}_{method}"), raw.get(f"BM_RawMjStep/{task}"))
# One H-NDP iteration (4 x 10 local + 10 global updates, the L_BC fit), L_BC
# minibatch capped (the default) and not (the loop before the cap).
for name, label in (("throw_hndp", "throw hndp (iteration)"),
                    ("throw_hndp_bc_all", "throw hndp, L_BC uncapped")):
    row(label, train.get(f"BM_HndpIteration/{name}/iterations:2"), raw.get("BM_RawMjStep/throw"))
PY
