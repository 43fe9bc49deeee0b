#!/usr/bin/env bash
# Streaming loop (tests/bench/bridge): wake-up lateness of the absolute-deadline
# loop (CLOCK_MONOTONIC, clock_nanosleep TIMER_ABSTIME) at 50 Hz and 1 kHz, 2 s
# each, driving 7 simulated drives over the in-process bus; and the CPU time of
# one master cycle. There is no peer streamer here (no CAN hardware); the
# "peer" column is the floor: a bare clock_nanosleep loop doing nothing,
# measured in the same run (ratio = ours p99 / bare p99). Set
# HNDP_BENCH_RT_PRIORITY=80 to try SCHED_FIFO + mlockall.
set -euo pipefail
root="${HNDP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
build="${HNDP_BUILD:-$root/build/release}"
bench="$build/tests/bench/bridge/stream_bench"
[[ -x "$bench" ]] || { echo "| stream | (not built: $bench) | | |"; exit 0; }
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
"$bench" --benchmark_format=json >"$tmp" 2>/dev/null
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
bare = {}
for b in d["benchmarks"]:
    if b["name"].startswith("BM_BareSleepJitter/"):
        bare[int(b["name"].split("/")[1])] = b
def fmt(b):
    return f"{b['min_us']:.1f} / {b['median_us']:.1f} / {b['p99_us']:.1f} / {b['max_us']:.1f} us, {int(b['overruns'])} overruns"
print("| streaming loop (7 sim drives, in-process bus) | ours | peer (bare clock_nanosleep loop) | ratio (p99 ours/bare) |")
print("|---|---|---|---|")
for b in d["benchmarks"]:
    name = b["name"]
    if name.startswith("BM_StreamJitter/"):
        hz = int(name.split("/")[1])
        rate = f"{hz} Hz" if hz < 1000 else f"{hz // 1000} kHz"
        p = bare.get(hz)
        ratio = f"{b['p99_us'] / p['p99_us']:.2f}" if p and p["p99_us"] > 0 else "—"
        print(f"| jitter {rate}, 2 s ({int(b['cycles'])} cycles, {b.get('label', '')}): wake-up lateness min / median / p99 / max "
              f"| {fmt(b)} | {fmt(p) if p else '—'} | {ratio} |")
    elif name == "BM_MasterCycle":
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
        print(f"| master cycle CPU time (7 RPDO + SYNC + 7 TPDO, sim drives incl.) | {b['cpu_time'] * scale:.2f} us | — | — |")
PY
