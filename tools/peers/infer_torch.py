#!/usr/bin/python3
"""PyTorch peer of tests/bench/infer: the same network, weights and input.

Reads DIR/net_HxWxC.{txt,bin} written by `infer_bench --export DIR`, builds the
default H-NDP network in PyTorch (NCHW; our HWC/OHWI weights permuted), checks
that it computes our output (features and head) and times one inference on one
thread: uint8 image -> normalise -> 3 conv+ReLU -> spatial softmax -> concat
robot state -> 3 dense. Prints one JSON line.

  /usr/bin/python3 tools/peers/infer_torch.py /tmp/net/net_224x224x3 [--runs 500]
"""
import argparse
import json
import resource
import sys
import time

import numpy as np
import torch


def load(base):
    data = np.fromfile(base + ".bin", dtype="<f4")
    out = {}
    with open(base + ".txt") as f:
        for line in f:
            name, off, *shape = line.split()
            shape = [int(s) for s in shape]
            n = int(np.prod(shape))
            off = int(off)
            # Entries without data carry their value in the shape column.
            if name == "flops" or name.endswith((".stride", ".padding")):
                out[name] = shape[0]
            else:
                out[name] = data[off:off + n].reshape(shape)
    return out


class Net(torch.nn.Module):
    def __init__(self, t):
        super().__init__()
        c = t["image"].shape[2]
        self.register_buffer("mean", torch.tensor(t["mean"]).view(1, c, 1, 1))
        self.register_buffer("std", torch.tensor(t["std"]).view(1, c, 1, 1))
        self.convs = torch.nn.ModuleList()
        for i in (1, 2, 3):
            w = torch.tensor(t[f"conv{i}.weight"]).permute(0, 3, 1, 2).contiguous()  # OHWI -> OIHW
            conv = torch.nn.Conv2d(w.shape[1], w.shape[0], w.shape[2:], stride=t[f"conv{i}.stride"],
                                   padding=t[f"conv{i}.padding"])
            conv.weight.data.copy_(w)
            conv.bias.data.copy_(torch.tensor(t[f"conv{i}.bias"]))
            self.convs.append(conv)
        self.temperature = float(t["softmax.temperature"][0])
        self.register_buffer("robot", torch.tensor(t["robot"]).view(1, -1))
        self.dense = torch.nn.ModuleList()
        for i in (1, 2, 3):
            w = torch.tensor(t[f"dense{i}.weight"])
            lin = torch.nn.Linear(w.shape[1], w.shape[0])
            lin.weight.data.copy_(w)
            lin.bias.data.copy_(torch.tensor(t[f"dense{i}.bias"]))
            self.dense.append(lin)

    def forward(self, image_u8):  # (1, C, H, W) uint8
        x = (image_u8.float() / 255.0 - self.mean) / self.std
        for conv in self.convs:
            x = torch.relu(conv(x))
        n, c, h, w = x.shape
        s = torch.softmax(x.view(n, c, h * w) / self.temperature, dim=2).view(n, c, h, w)
        xs = torch.linspace(-1.0, 1.0, w)
        ys = torch.linspace(-1.0, 1.0, h)
        ex = (s.sum(dim=2) * xs).sum(dim=2)
        ey = (s.sum(dim=3) * ys).sum(dim=2)
        feat = torch.cat([ex, ey], dim=1)
        y = torch.cat([feat, self.robot], dim=1)
        y = torch.relu(self.dense[0](y))
        y = torch.relu(self.dense[1](y))
        return feat, self.dense[2](y)


def rel_err(a, b):
    a, b = np.asarray(a, np.float64).ravel(), np.asarray(b, np.float64).ravel()
    return float(np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b))))


def time_calls(call, runs, warmup=20):
    """Wall-clock and thread-CPU milliseconds of `runs` calls, after `warmup` unmeasured ones,
    and the page faults and context switches of each (getrusage of the thread), as
    `infer_bench --latency` reports them; every run is listed so that rounds can be pooled."""
    for _ in range(warmup):
        call()
    wall, cpu, faults, switches = [], [], [], []
    for _ in range(runs):
        r0 = resource.getrusage(resource.RUSAGE_THREAD)
        w0, c0 = time.perf_counter_ns(), time.thread_time_ns()
        call()
        c1, w1 = time.thread_time_ns(), time.perf_counter_ns()
        r1 = resource.getrusage(resource.RUSAGE_THREAD)
        cpu.append((c1 - c0) * 1e-6)
        wall.append((w1 - w0) * 1e-6)
        faults.append(r1.ru_minflt - r0.ru_minflt + r1.ru_majflt - r0.ru_majflt)
        switches.append(r1.ru_nivcsw - r0.ru_nivcsw + r1.ru_nvcsw - r0.ru_nvcsw)
    return {"runs": runs,
            "p50_ms": float(np.median(wall)), "p99_ms": float(np.percentile(wall, 99)),
            "cpu_p50_ms": float(np.median(cpu)), "cpu_p99_ms": float(np.percentile(cpu, 99)),
            "wall_ms": [round(v, 4) for v in wall], "cpu_ms": [round(v, 4) for v in cpu],
            "faults": faults, "switches": switches}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("net", help="path prefix of the exported net (without .txt/.bin)")
    ap.add_argument("--runs", type=int, default=500)
    ap.add_argument("--mode", choices=["frozen", "eager"], default="frozen",
                    help="frozen: torch.jit.optimize_for_inference (oneDNN weights prepacked, "
                    "conv+ReLU fused; PyTorch at its best); eager: plain nn.Module")
    args = ap.parse_args()
    torch.set_num_threads(1)
    t = load(args.net)
    net = Net(t).eval()
    for p in net.parameters():
        p.requires_grad_(False)
    if args.mode == "frozen":
        with torch.no_grad():
            net = torch.jit.optimize_for_inference(torch.jit.script(net))
    img = torch.tensor(t["image"]).round().to(torch.uint8).permute(2, 0, 1).unsqueeze(0).contiguous()
    with torch.inference_mode():
        feat, out = net(img)
        timing = time_calls(lambda: net(img), args.runs)
    print(json.dumps({
        "peer": f"PyTorch {torch.__version__} {args.mode}",
        "net": args.net.rsplit("/", 1)[-1],
        **timing,
        "gflop": t["flops"] * 1e-9,
        "features_err": rel_err(feat.numpy(), t["expected.features"]),
        "output_err": rel_err(out.numpy(), t["expected.output"]),
    }))


if __name__ == "__main__":
    sys.exit(main())
