#!/usr/bin/env python3
"""PyTorch CPU peer of tests/bench/train: the same network (conv7x7/2 64,
conv5x5 32, conv5x5 32, ReLUs, spatial softmax with a learned temperature,
+ q + tool position, FC 40 ReLU, FC 40 ReLU, NDP head -> DMP rollout as one
matrix product with a fixed T x (N+3) response map, trajectory MSE), forward
+ backward of one batch, timed. Prints JSON {"peer", "images_per_s", ...}.

  train_torch.py --size 100x100x1 --batch 32 --threads 2 [--seconds 6]
"""
import argparse
import json
import time

import torch
import torch.nn.functional as F


class Net(torch.nn.Module):
    def __init__(self, h, w, c, dof=7, n_basis=10, points=350):
        super().__init__()
        self.conv1 = torch.nn.Conv2d(c, 64, 7, stride=2)
        self.conv2 = torch.nn.Conv2d(64, 32, 5)
        self.conv3 = torch.nn.Conv2d(32, 32, 5)
        self.temperature = torch.nn.Parameter(torch.ones(1))
        self.fc1 = torch.nn.Linear(64 + dof + 3, 40)
        self.fc2 = torch.nn.Linear(40, 40)
        self.head = torch.nn.Linear(40, dof * (n_basis + 1))
        oh = ((h - 7) // 2 + 1) - 8
        ow = ((w - 7) // 2 + 1) - 8
        self.register_buffer("xs", torch.linspace(-1, 1, ow).repeat(oh))
        self.register_buffer("ys", torch.linspace(-1, 1, oh).repeat_interleave(ow))
        # Response map: positions = R[:, :N] @ (w * scale) + R[:, N] g + R[:, N+1] y0 + R[:, N+2] dy0.
        self.register_buffer("response", torch.randn(points, n_basis + 3) * 0.1)
        self.dof, self.n_basis = dof, n_basis

    def forward(self, image, q, ee):
        x = F.relu(self.conv1(image))
        x = F.relu(self.conv2(x))
        x = F.relu(self.conv3(x))
        b, c = x.shape[0], x.shape[1]
        s = torch.softmax(x.reshape(b, c, -1) / self.temperature, dim=-1)
        feat = torch.cat([s @ self.xs, s @ self.ys, q, ee], dim=1)
        h = F.relu(self.fc1(feat))
        h = F.relu(self.fc2(h))
        o = self.head(h).reshape(b, self.dof, self.n_basis + 1)
        goal = q + o[:, :, 0]
        weights = 50.0 * o[:, :, 1:]
        params = torch.cat([weights, goal.unsqueeze(-1), q.unsqueeze(-1),
                            torch.zeros_like(goal).unsqueeze(-1)], dim=-1)  # b x dof x (N+3)
        return torch.einsum("tk,bdk->btd", self.response, params)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", default="100x100x1")
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seconds", type=float, default=6.0)
    a = ap.parse_args()
    h, w, c = (int(v) for v in a.size.split("x"))
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    net = Net(h, w, c)
    image = torch.randn(a.batch, c, h, w)
    q = torch.randn(a.batch, 7)
    ee = torch.randn(a.batch, 3)
    target = torch.randn(a.batch, 350, 7)

    def step():
        net.zero_grad(set_to_none=True)
        loss = F.mse_loss(net(image, q, ee), target)
        loss.backward()

    for _ in range(2):
        step()
    n, start, cpu0 = 0, time.perf_counter(), time.process_time()
    while True:
        step()
        n += 1
        elapsed = time.perf_counter() - start
        if elapsed >= a.seconds and n >= 3:
            break
    cpu = time.process_time() - cpu0  # all threads of this process
    print(json.dumps({"peer": f"pytorch {torch.__version__}", "size": a.size,
                      "threads": torch.get_num_threads(), "batch": a.batch,
                      "images_per_s": a.batch * n / elapsed,
                      "images_per_cpu_s": a.batch * n / cpu}))


if __name__ == "__main__":
    main()
