#!/usr/bin/env python3
"""Peer for the DMP rollout benchmark: the NDP reference integration loop.

Written after the public reference (shikharbahl/neural-dynamic-policies,
dmp/dmp/utils/dmp_layer.py, `integrate`): a Python for-loop over the Euler
sub-steps on torch tensors, conventions of docs/DMP.md (scaled forcing).
Times a 350-point x 7-DoF rollout with N = 10 on one thread (thread CPU time) and prints JSON
{"median_us", "p10_us", "p90_us", "runs"}. With --golden FILE it instead checks
the loop against a golden rollout and prints {"max_abs_err"}.
"""
import argparse
import json
import math
import statistics
import time

import torch


def integrate(w, goal, y0, dy0, substeps, a_x=1.0, a_z=25.0, tau=1.0):
    """w [dof][N], goal/y0/dy0 [dof] -> positions [substeps][dof] (rows after each sub-step)."""
    n = w.shape[1]
    c = torch.exp(-a_x * torch.linspace(0, 1, n, dtype=w.dtype))
    h = torch.ones(n, dtype=w.dtype) * n ** 1.5 / c / a_x
    b_z = a_z / 4
    dt = tau / substeps
    y, z, x = y0.clone(), dy0 * tau, 1.0
    out = torch.zeros((substeps, w.shape[0]), dtype=w.dtype)
    for i in range(substeps):
        x = x + (-a_x * x / tau) * dt
        psi = torch.exp(-h * (x - c) ** 2)
        f = torch.mv(w, psi) * x * (goal - y0) / torch.sum(psi)
        dz = a_z * (b_z * (goal - y) - z) + f
        y = y + (z / tau) * dt
        z = z + (dz / tau) * dt
        out[i] = y
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--golden", help="check against a tests/data/dmp_golden file instead")
    a = ap.parse_args()
    torch.set_num_threads(1)
    if a.golden:
        g = json.load(open(a.golden))
        t = lambda v: torch.tensor(v, dtype=torch.float32)
        y = integrate(t(g["w"]), t(g["goal"]), t(g["y0"]), t(g["dy0"]), g["substeps"],
                      g["a_x"], g["a_z"], g["tau"])
        err = (y - t(g["y_after_step"])).abs().max().item()
        print(json.dumps({"max_abs_err": err}))
        return
    dof, n, steps = 7, 10, 350
    w = torch.tensor([[50 * math.sin((d * n + i) * 0.7) for i in range(n)] for d in range(dof)])
    y0 = torch.tensor([0.1 * d for d in range(dof)])
    goal = y0 + 0.5
    dy0 = torch.zeros(dof)
    with torch.no_grad():
        for _ in range(5):
            integrate(w, goal, y0, dy0, steps)
        times = []
        for _ in range(a.runs):
            t0 = time.thread_time()
            integrate(w, goal, y0, dy0, steps)
            times.append((time.thread_time() - t0) * 1e6)
    times.sort()
    print(json.dumps({"median_us": statistics.median(times),
                      "p10_us": times[len(times) // 10], "p90_us": times[9 * len(times) // 10],
                      "runs": a.runs, "torch": torch.__version__}))


if __name__ == "__main__":
    main()
