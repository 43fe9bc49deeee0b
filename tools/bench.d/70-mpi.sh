#!/usr/bin/env bash
# MPI scale-out (docs/SCALE.md): the same `hndp train --task scoop` per phase
# at 1 rank x 2 threads (the peer) and 2 ranks x 1 thread under mpirun (ours),
# interleaved, best of HNDP_MPI_RUNS (2) each; ratio = peer time / ours (> 1:
# the ranks are faster). Then the bytes each rank moved per optimiser step,
# counted by the trainer (`--timings`: the losses gathered, the gradient
# folded and broadcast), beside the model's 12 P + 8 (terms + 1) B / N, and
# the scaling model's predicted distillation speedup at 8, 64 and 512 ranks.
# Then `hndp eval` of the model on 100 test scenes, 1 process vs 2 ranks.
# Env: HNDP_BUILD, HNDP_MPI_RUNS (2), HNDP_MPI_CONFIG (a train config JSON;
# default: the small budget cut to 2 rounds of 10 epochs, 5 pretraining epochs).
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
runs="${HNDP_MPI_RUNS:-2}"
hndp="$build/tools/hndp/hndp"
[[ -x "$hndp" ]] || { echo "| mpi | (not built: $hndp) | | |"; exit 0; }
command -v mpirun >/dev/null || { echo "| mpi | (mpirun missing: tools/bootstrap) | | |"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cfg="${HNDP_MPI_CONFIG:-$tmp/cfg.json}"
[[ -n "${HNDP_MPI_CONFIG:-}" ]] ||
  echo '{"budget": "small", "rounds": 2, "epochs": 10, "pretrain_epochs": 5}' >"$cfg"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for ((i = 0; i < runs; ++i)); do
  HNDP_THREADS=2 "$hndp" train --task scoop --config "$cfg" --out "$tmp/one.hndp" --timings \
    | grep -E '^(timings|traffic)' >"$tmp/one_$i.txt"
  HNDP_THREADS=1 mpirun --oversubscribe -np 2 "$hndp" train --task scoop --config "$cfg" \
    --out "$tmp/two.hndp" --timings | grep -E '^(timings|traffic)' >"$tmp/two_$i.txt"
done
# Evaluation: the scenes shared by the ranks (the verdicts must be the same).
for ((i = 0; i < runs; ++i)); do
  s=$(date +%s.%N)
  "$hndp" eval --task scoop --model "$tmp/one.hndp" --scene-seeds test >"$tmp/eval_one.txt" || true
  echo "$s $(date +%s.%N)" >"$tmp/eval_one_$i.t"
  s=$(date +%s.%N)
  mpirun --oversubscribe -np 2 "$hndp" eval --task scoop --model "$tmp/one.hndp" \
    --scene-seeds test >"$tmp/eval_two.txt" || true
  echo "$s $(date +%s.%N)" >"$tmp/eval_two_$i.t"
done
sed -i '/^mpi: /d' "$tmp/eval_two.txt"
cmp -s "$tmp/eval_one.txt" "$tmp/eval_two.txt" && same_eval=yes || same_eval=NO
cmp -s "$tmp/one.hndp" "$tmp/two.hndp" && same=yes || same=NO
/usr/bin/python3 - "$tmp" "$runs" "$same" "$same_eval" <<'PY'
import math, re, sys
tmp, runs, same, same_eval = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
def parse(path):
    t = open(path).read()
    v = {k: float(x) for k, x in re.findall(r"(fit|pretrain|distill|judge) ([0-9.]+) s", t)}
    v["steps"] = int(re.search(r"(\d+) optimiser steps", t).group(1))
    v["params"] = int(re.search(r"(\d+) parameters", t).group(1))
    distill = re.search(r"traffic per optimiser step, distill.*", t)
    v["traffic"] = [(float(a), float(b)) for a, b in re.findall(
        r"sent ([0-9.]+) B, received ([0-9.]+) B", distill.group(0) if distill else "")]
    return v
one = [parse(f"{tmp}/one_{i}.txt") for i in range(runs)]
two = [parse(f"{tmp}/two_{i}.txt") for i in range(runs)]
print(f"| scoop train per phase, best of {runs} [s] | 2 ranks x 1 thread | 1 rank x 2 threads | speed-up |")
print("|---|---|---|---|")
for phase in ("fit", "pretrain", "distill", "judge"):
    o, p = min(r[phase] for r in two), min(r[phase] for r in one)
    print(f"| {phase} | {o:.2f} | {p:.2f} | {p / o:.2f} |" if o > 0 else f"| {phase} | {o:.2f} | {p:.2f} | |")
def wall(name):
    return min(float(b) - float(a) for a, b in
               (open(f"{tmp}/eval_{name}_{i}.t").read().split() for i in range(runs)))
e1, e2 = wall("one"), wall("two")
print(f"| eval, 100 test scenes (wall) | {e2:.2f} | {e1:.2f} | {e1 / e2:.2f} |")
print(f"| model bytes identical | {same} | | |")
print(f"| eval output identical | {same_eval} | | |")
P, steps = one[0]["params"], one[0]["steps"]
for r, (sent, received) in enumerate(two[0]["traffic"]):
    print(f"| rank {r} bytes per distillation step, counted (sent + received) | "
          f"{sent:.0f} + {received:.0f} = {sent + received:.0f} | | |")
# The model: the fold passes P floats in and out, the broadcast delivers P, the
# losses are gathered: 8 P + 8 + losses at the chain's ends (both, for 2 ranks).
print(f"| bytes per optimiser step per rank, model (P = {P}) | {8 * P + 8} + losses | | |")
# Scaling model for one distillation step (docs/SCALE.md): compute c per
# sample measured here (1 process, 2 threads -> per core), the batch B shared
# as ceil(B/N), the fold pipelined in segments of 32768 floats through N ranks
# (latency a, bandwidth b), a binomial broadcast of P floats.
# CPU s per sample: 2 cores over the minibatch steps of pretraining and distillation (batch 16).
c = 2 * min(r["pretrain"] + r["distill"] for r in one) / (steps * 16)
B, seg = 32, 32768
S = math.ceil(P / seg)
for name, a, b in (("10 GbE (50 us, 1.25 GB/s)", 50e-6, 1.25e9), ("IB 100 Gb/s (2 us, 12 GB/s)", 2e-6, 12e9)):
    for n in (8, 64, 512):
        compute = math.ceil(B / n) * c
        comm = (n - 1 + S) * (a + 4 * min(P, seg) / b) + math.ceil(math.log2(n)) * (a + 4 * P / b)
        print(f"| predicted distill step speed-up, {n} ranks, {name}, batch {B}, P {P} | "
              f"{B * c / (compute + comm):.1f} | | |")
PY
