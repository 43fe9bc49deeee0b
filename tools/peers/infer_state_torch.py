#!/usr/bin/env python3
"""Peer for the RL policy decision benchmark: the same decision in PyTorch.

Reads the network, one observation and our plan exported by
`state_infer_bench --export FILE` and runs the decision the way the public NDP
RL code does (nn.Linear + tanh on one observation, then the Euler loop of
ndp_rollout.integrate over T * l sub-steps, every l-th row kept): normalise
and clip the observation, dense/tanh layers, goal = y0 + goal_scale * out,
w = weight_scale * out, y0 and dy0 (rad/s, divided by k = tau / (T period) for
DMP time) from the raw observation. Checks that it gives our plan and times it
on one thread (thread CPU time). Prints JSON {"median_us", "p10_us", "p90_us",
"runs", "max_abs_err", "torch"}.
"""
import argparse
import json
import os
import statistics
import sys
import time

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ndp_rollout import integrate  # noqa: E402


def build(net):
    layers = []
    i = 0
    while f"w{i}" in net:
        out_n, in_n = net[f"w{i}_shape"]
        lin = torch.nn.Linear(in_n, out_n)
        with torch.no_grad():
            lin.weight.copy_(torch.tensor(net[f"w{i}"]).reshape(out_n, in_n))
            lin.bias.copy_(torch.tensor(net[f"b{i}"]))
        layers.append(lin)
        i += 1
    return layers


def decide(net, layers, obs, mean, std, gs, ws):
    dof, n = net["dof"], net["n_basis"]
    x = torch.clamp((obs - mean) / std, -net["clip"], net["clip"]).float()
    for k, lin in enumerate(layers):
        x = lin(x)
        if k + 1 < len(layers):
            x = torch.tanh(x)
    out = x.reshape(dof, n + 1)
    y0 = obs[net["pos"]:net["pos"] + dof].float()
    k = net["tau"] / (net["points"] * net["period"])
    dy0 = obs[net["vel"]:net["vel"] + dof].float() / k
    goal = y0 + gs * out[:, 0]
    w = ws[:, None] * out[:, 1:]
    steps = net["points"] * net["substeps"]
    y = integrate(w, goal, y0, dy0, steps, net["a_x"], net["a_z"], net["tau"])
    return y[net["substeps"] - 1::net["substeps"]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("export", help="JSON written by state_infer_bench --export")
    ap.add_argument("--runs", type=int, default=2000)
    a = ap.parse_args()
    torch.set_num_threads(1)
    net = json.load(open(a.export))
    layers = build(net)
    obs = torch.tensor(net["observation"], dtype=torch.float64)
    mean = torch.tensor(net["mean"], dtype=torch.float64)
    std = torch.sqrt(torch.tensor(net["variance"], dtype=torch.float64) + net["eps"])
    gs = torch.tensor(net["goal_scale"])
    ws = torch.tensor(net["weight_scale"])
    with torch.no_grad():
        plan = decide(net, layers, obs, mean, std, gs, ws)
        ours = torch.tensor(net["ours"]).reshape(plan.shape)
        err = (plan - ours).abs().max().item()
        for _ in range(20):
            decide(net, layers, obs, mean, std, gs, ws)
        times = []
        for _ in range(a.runs):
            t0 = time.thread_time()
            decide(net, layers, obs, mean, std, gs, ws)
            times.append((time.thread_time() - t0) * 1e6)
    times.sort()
    print(json.dumps({"median_us": statistics.median(times), "p10_us": times[len(times) // 10],
                      "p90_us": times[9 * len(times) // 10], "runs": a.runs,
                      "max_abs_err": err, "torch": torch.__version__}))


if __name__ == "__main__":
    main()
