#!/usr/bin/env bash
# MPI scale-out (docs/SCALE.md): the same `hndp train --task scoop` per phase
# at 1 rank x 2 threads (the peer) and 2 ranks x 1 thread under mpirun (ours),
# interleaved, best of HNDP_MPI_RUNS (2) each; ratio = peer time / ours (> 1:
# the ranks are faster). Then the bytes each rank moves per optimiser step
# (from the algorithm: the gradient fold receives and sends P floats, the
# broadcast delivers P floats, the per-sample losses are gathered) and the
# scaling model's predicted distillation speedup at 8, 64 and 512 ranks.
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
    | grep '^timings:' >"$tmp/one_$i.txt"
  HNDP_THREADS=1 mpirun --oversubscribe -np 2 "$hndp" train --task scoop --config "$cfg" \
    --out "$tmp/two.hndp" --timings | grep '^timings:' >"$tmp/two_$i.txt"
done
cmp -s "$tmp/one.hndp" "$tmp/two.hndp" && same=yes || same=NO
/usr/bin/python3 - "$tmp" "$runs" "$same" <<'PY'
import math, re, sys
tmp, runs, same = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def parse(path):
    t = open(path).read()
    v = {k: float(x) for k, x in re.findall(r"(fit|pretrain|distill|judge) ([0-9.]+) s", t)}
    v["steps"] = int(re.search(r"(\d+) optimiser steps", t).group(1))
    v["params"] = int(re.search(r"(\d+) parameters", t).group(1))
    return v
one = [parse(f"{tmp}/one_{i}.txt") for i in range(runs)]
two = [parse(f"{tmp}/two_{i}.txt") for i in range(runs)]
print(f"| scoop train per phase, best of {runs} [s] | 2 ranks x 1 thread | 1 rank x 2 threads | speed-up |")
print("|---|---|---|---|")
for phase in ("fit", "pretrain", "distill", "judge"):
    o, p = min(r[phase] for r in two), min(r[phase] for r in one)
    print(f"| {phase} | {o:.2f} | {p:.2f} | {p / o:.2f} |" if o > 0 else f"| {phase} | {o:.2f} | {p:.2f} | |")
print(f"| model bytes identical | {same} | | |")
P, steps = one[0]["params"], one[0]["steps"]
fold = 2 * 4 * P  # the fold: P floats in from the rank before, P out to the next
bcast = 4 * P     # the result, from the last rank
print(f"| bytes per optimiser step per rank (P = {P}) | {fold + bcast} | | |")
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
