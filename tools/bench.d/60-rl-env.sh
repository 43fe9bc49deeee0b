#!/usr/bin/env bash
# RL environments (tests/bench/rl): environment steps per CPU second, one
# thread, for each task end to end (Env::Step: servo targets, 5 physics
# substeps with gravity compensation, kinematics, reward, observation; random
# actions, a new random context every 50 steps) beside raw mj_step on the same
# MuJoCo model from the same start states, 5 steps per environment step: the
# limit. ratio = ours / limit (1 = no overhead at all). Per CPU second, since
# the machine may be shared.
# Env: HNDP_BUILD, HNDP_ROOT, HNDP_RL_BENCH_SECONDS (2).
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
seconds="${HNDP_RL_BENCH_SECONDS:-2}"
bench="$build/tests/bench/rl/rl_env_bench"
[[ -x "$bench" ]] || { echo "| rl env | (not built: $bench) | | |"; exit 0; }
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
"$bench" --benchmark_min_time="$seconds" --benchmark_format=json >"$tmp" 2>/dev/null
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)
/usr/bin/python3 - "$tmp" "$cpu" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
rate = {b["name"]: b["env_steps_per_s"] for b in d["benchmarks"]}
print(f"| RL env steps per CPU second, 1 thread ({sys.argv[2]}) | ours (Env::Step) | limit (raw mj_step x 5) | ours/limit |")
print("|---|---|---|---|")
for task in ("throw", "pick", "catch"):
    ours, limit = rate.get(f"BM_EnvStep/{task}"), rate.get(f"BM_RawMjStep/{task}")
    if ours is None or limit is None:
        print(f"| {task} | (no result) | | |")
        continue
    print(f"| {task} | {ours:,.0f} | {limit:,.0f} | {ours / limit:.2f} |")
PY
echo
# The scripted controllers (tests/bench/rl/rl_scripted_bench): success of 50
# episodes per task at uniform contexts, per k-means region. No peer.
scripted="$build/tests/bench/rl/rl_scripted_bench"
[[ -x "$scripted" ]] || exit 0
"$scripted" --benchmark_format=json >"$tmp" 2>/dev/null
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print("| scripted controller, 50 uniform contexts | success | per region (k-means, 4) | mean return |")
print("|---|---|---|---|")
for b in d["benchmarks"]:
    task = b["name"].split("/")[1]
    regions = ", ".join(f"{int(b[f'region{r}_success'])}/{int(b[f'region{r}_episodes'])}" for r in range(4))
    print(f"| {task} | {int(b['success'])}/{int(b['episodes'])} | {regions} | {b['mean_return']:.2f} |")
PY
