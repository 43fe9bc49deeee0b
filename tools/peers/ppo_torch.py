#!/usr/bin/env python3
"""PyTorch peer of hndp's PPO (rl/learn, docs/RL.md "Learning").

The same formulas on the same networks, written after the public
pytorch-a2c-ppo-acktr PPO (a2c_ppo_acktr/algo/ppo.py) that the NDP paper uses:
a tanh MLP policy mean with a learned state-independent log-std, a separate
tanh MLP value net, the clipped surrogate, the clipped value loss and the
entropy bonus; for NDP-PPO the mean is the NDP plan (the MLP gives a DMP goal
and N weights per joint, the DMP is Euler-integrated from the observed joint
positions and velocities, the decision is the plan's per-step increments in
action units), plus the H-NDP terms alpha KL(pi || pi_g) and L_BC.

  ppo_torch.py record OUT.json
      Builds fixed float64 cases (random parameters and minibatches, seeded)
      and writes their inputs, loss terms and full gradients in hndp's flat
      parameter layout [policy MLP | log_std | value MLP], each MLP layer
      W [out][in] then b [out]. tests/rl/learn/torch_match_test.cpp replays
      them through PpoModel<double>::Gradient (no Python at test time).

  ppo_torch.py bench --kind ppo|ndp [--obs 32] [--threads 1] [--seconds 3]
      Times full PPO updates (epochs x minibatches of forward, backward,
      gradient clipping and Adam) on a synthetic rollout of 10 envs x 50 steps,
      float32, as tests/bench/rl does; prints JSON {"peer", "samples_per_s",
      "samples_per_cpu_s", ...}. A sample is one transition in one epoch.
"""
import argparse
import json
import math
import re
import sys
import time

import torch

LOG_SQRT_2PI = 0.5 * math.log(2 * math.pi)


# ---------------------------------------------------------------- networks --
class Mlp(torch.nn.Module):
    """tanh hidden layers, linear output (hndp::rl::Mlp)."""

    def __init__(self, sizes, dtype):
        super().__init__()
        self.layers = torch.nn.ModuleList(
            torch.nn.Linear(a, b, dtype=dtype) for a, b in zip(sizes[:-1], sizes[1:]))

    def forward(self, x):
        for i, layer in enumerate(self.layers):
            x = layer(x)
            if i + 1 < len(self.layers):
                x = torch.tanh(x)
        return x

    def flat(self):
        return [t for layer in self.layers for t in (layer.weight, layer.bias)]


def integrate(w, g, y0, dy0, n, points, substeps, a_x, a_z, tau, scale=None):
    """Batched DMP, the reference Euler loop (like the NDP code's `integrate`, docs/DMP.md
    conventions): w [B][dof][N], g/y0/dy0 [B][dof] -> positions [B][points][dof]. The forcing
    is scaled by g - y0 unless `scale` is given."""
    s = points * substeps
    dt = tau / s
    c = torch.exp(-a_x * torch.arange(n, dtype=w.dtype) / (n - 1))
    h = n ** 1.5 / c / a_x
    b_z = a_z / 4
    scale = g - y0 if scale is None else scale
    x, y, z = 1.0, y0, dy0 * tau
    out = []
    for k in range(1, s + 1):
        x = x + (-a_x * x / tau) * dt
        psi = torch.exp(-h * (x - c) ** 2)  # [N]
        f = (w * psi).sum(-1) / psi.sum() * x * scale
        dz = a_z * (b_z * (g - y) - z) + f
        y = y + (z / tau) * dt
        z = z + (dz / tau) * dt
        if k % substeps == 0:
            out.append(y)
    return torch.stack(out, dim=1)


def dmp_response(n_basis, points, substeps, a_x, a_z, tau, dtype):
    """The rollout is linear in (u_0..u_{N-1}, g, y0, dy0) with u = w (g - y0): its map
    R [points][N + 3], from `integrate` of unit inputs with the forcing unscaled."""
    eye = torch.eye(n_basis + 3, dtype=dtype)
    y = integrate(eye[:, None, :n_basis], eye[:, None, n_basis], eye[:, None, n_basis + 1],
                  eye[:, None, n_basis + 2], n_basis, points, substeps, a_x, a_z, tau,
                  scale=torch.ones(1, dtype=dtype))
    return y[:, :, 0].T


class Policy(torch.nn.Module):
    """Decision mean + log-std + value, hndp's PpoModel."""

    def __init__(self, spec, dtype):
        super().__init__()
        self.spec = spec
        obs, act = spec["observation_size"], spec["action_size"]
        self.ndp = spec["kind"] == "ndp"
        if self.ndp:
            self.T, self.N = spec["points"], spec["n_basis"]
            out = act * (self.N + 1)
        else:
            self.T, out = 1, act
        self.mean_net = Mlp([obs] + spec["hidden"] + [out], dtype)
        self.log_std = torch.nn.Parameter(torch.zeros(self.T * act, dtype=dtype))
        self.value_net = Mlp([obs] + spec["value_hidden"] + [1], dtype)
        if self.ndp:
            self.register_buffer("response", dmp_response(
                self.N, self.T, spec["substeps"], spec["a_x"], spec["a_z"], spec["tau"], dtype))

    def flat(self):
        return self.mean_net.flat() + [self.log_std] + self.value_net.flat()

    def mean(self, obs_norm, obs_raw, loop=True):
        o = self.mean_net(obs_norm)
        if not self.ndp:
            return o
        sp, act, n = self.spec, self.spec["action_size"], self.N
        q = obs_raw[:, sp["joint_position_offset"]:sp["joint_position_offset"] + act]
        dq = obs_raw[:, sp["joint_velocity_offset"]:sp["joint_velocity_offset"] + act]
        k = sp["tau"] / (self.T * sp["control_period"])  # physical = k * DMP time
        o = o.reshape(-1, act, n + 1)
        g = q + sp["goal_scale"] * o[:, :, 0]
        w = sp["weight_scale"] * o[:, :, 1:]
        if loop:
            y = integrate(w, g, q, dq / k, n, self.T, sp["substeps"], sp["a_x"], sp["a_z"],
                          sp["tau"])
        else:  # the response map: the same linear map, one matrix product
            p = torch.cat([w * (g - q).unsqueeze(-1), g.unsqueeze(-1), q.unsqueeze(-1),
                           (dq / k).unsqueeze(-1)], dim=-1)
            y = torch.einsum("tk,bdk->btd", self.response, p)
        prev = torch.cat([q.unsqueeze(1), y[:, :-1]], dim=1)
        return ((y - prev) / sp["action_scale"]).reshape(obs_norm.shape[0], -1)


def log_prob(mean, log_std, x):
    return (-0.5 * ((x - mean) * torch.exp(-log_std)) ** 2 - log_std - LOG_SQRT_2PI).sum(-1)


def entropy(log_std):
    return (0.5 + LOG_SQRT_2PI + log_std).sum(-1)


def kl(mean_p, log_std_p, mean_q, log_std_q):
    """The paper's D_KL(pi_p || pi_q), per dimension, summed."""
    return (log_std_q - log_std_p
            + (torch.exp(2 * log_std_p) + (mean_p - mean_q) ** 2) / (2 * torch.exp(2 * log_std_q))
            - 0.5).sum(-1)


def bc(mean, target, steps):
    """L_BC on plan positions: cumulative sums of the increments."""
    p = mean.reshape(mean.shape[0], steps, -1).cumsum(1)
    t = target.reshape(target.shape[0], steps, -1).cumsum(1)
    return ((p - t) ** 2).sum((1, 2)).mean()


def ppo_loss(policy, b, clip, value_coef, entropy_coef, extras=None):
    """ppo.py's update body for one minibatch (clipped value loss on)."""
    mean = policy.mean(b["obs_norm"], b["obs_raw"])
    values = policy.value_net(b["obs_norm"]).squeeze(-1)
    lp = log_prob(mean, policy.log_std, b["decision"])
    ent = entropy(policy.log_std).expand(mean.shape[0]).mean()
    ratio = torch.exp(lp - b["old_log_prob"])
    surr1 = ratio * b["advantage"]
    surr2 = torch.clamp(ratio, 1.0 - clip, 1.0 + clip) * b["advantage"]
    action_loss = -torch.min(surr1, surr2).mean()
    v_clipped = b["old_value"] + (values - b["old_value"]).clamp(-clip, clip)
    value_loss = 0.5 * torch.max((values - b["ret"]) ** 2, (v_clipped - b["ret"]) ** 2).mean()
    total = value_loss * value_coef + action_loss - ent * entropy_coef
    terms = {"action_loss": action_loss, "value_loss": value_loss, "entropy": ent}
    if extras:
        kl_loss = extras["kl_alpha"] * kl(mean, policy.log_std, extras["kl_mean"],
                                          extras["kl_log_std"]).mean()
        bc_mean = policy.mean(extras["bc_obs_norm"], extras["bc_obs_raw"])
        bc_loss = extras["bc_coef"] * bc(bc_mean, extras["bc_target_mean"], policy.T)
        total = total + kl_loss + bc_loss
        terms.update(kl_loss=kl_loss, bc_loss=bc_loss)
    terms["total"] = total
    return terms


# ------------------------------------------------------------------ record --
def uniform(gen, shape, lo, hi, dtype):
    return lo + (hi - lo) * torch.rand(shape, generator=gen, dtype=dtype)


def make_case(name, spec, seed, n=8, with_extras=False):
    dtype = torch.float64
    gen = torch.Generator().manual_seed(seed)
    policy = Policy(spec, dtype)
    with torch.no_grad():
        for p in policy.flat():
            p.copy_(uniform(gen, p.shape, -0.5, 0.5, dtype))
    obs = spec["observation_size"]
    b = {"obs_norm": uniform(gen, (n, obs), -2, 2, dtype),
         "obs_raw": uniform(gen, (n, obs), -1, 1, dtype)}
    with torch.no_grad():
        mean = policy.mean(b["obs_norm"], b["obs_raw"])
        value = policy.value_net(b["obs_norm"]).squeeze(-1)
        b["decision"] = mean + uniform(gen, mean.shape, -1, 1, dtype)
        lp = log_prob(mean, policy.log_std, b["decision"])
    # Ratios and value changes well inside or well outside the 0.1 clip: every branch counts.
    ratio_offsets = torch.tensor([0.02, -0.5, 0.6, -0.03], dtype=dtype).repeat(n // 4 + 1)[:n]
    value_offsets = torch.tensor([0.5, -0.02, -0.4], dtype=dtype).repeat(n // 3 + 1)[:n]
    b["old_log_prob"] = lp + ratio_offsets
    b["advantage"] = uniform(gen, (n,), -2, 2, dtype)
    b["old_value"] = value + value_offsets
    b["ret"] = uniform(gen, (n,), -1, 1, dtype)
    extras = None
    if with_extras:
        dim = mean.shape[1]
        extras = {"kl_mean": uniform(gen, (n, dim), -1, 1, dtype),
                  "kl_log_std": uniform(gen, (dim,), -0.5, 0.5, dtype), "kl_alpha": 0.3,
                  "bc_obs_norm": uniform(gen, (3, obs), -2, 2, dtype),
                  "bc_obs_raw": uniform(gen, (3, obs), -1, 1, dtype),
                  "bc_target_mean": uniform(gen, (3, dim), -1, 1, dtype), "bc_coef": 0.7}
    options = {"clip": 0.1, "value_coef": 0.5, "entropy_coef": 0.01}
    terms = ppo_loss(policy, b, options["clip"], options["value_coef"], options["entropy_coef"],
                     extras)
    params = policy.flat()
    grads = torch.autograd.grad(terms["total"], params)
    if policy.ndp:  # the response map and the loop are the same linear map
        with torch.no_grad():
            fast = policy.mean(b["obs_norm"], b["obs_raw"], loop=False)
        assert torch.allclose(fast, mean, atol=1e-10), "response map != Euler loop"

    def flat(ts):
        return torch.cat([t.detach().reshape(-1) for t in ts]).tolist()

    case = {"name": name, "spec": spec, "options": options, "count": n,
            "parameters": flat(params),
            "batch": {k: v.reshape(-1).tolist() for k, v in b.items()},
            "loss": {k: float(v) for k, v in terms.items()},
            "gradient": flat(grads)}
    if extras:
        case["extras"] = {k: (v.reshape(-1).tolist() if torch.is_tensor(v) else v)
                          for k, v in extras.items()}
    return case


def ndp_spec(obs, act, hidden, value_hidden, points=5, n_basis=4, a_z=25.0):
    return {"kind": "ndp", "observation_size": obs, "action_size": act, "hidden": hidden,
            "value_hidden": value_hidden, "points": points, "n_basis": n_basis, "substeps": 8,
            "a_x": 1.0, "a_z": a_z, "tau": 1.0, "control_period": 0.05, "action_scale": 0.05,
            "goal_scale": 0.25, "weight_scale": 3.0, "joint_position_offset": 0,
            "joint_velocity_offset": act}


def record(out):
    mlp = {"kind": "gaussian_mlp", "observation_size": 6, "action_size": 3, "hidden": [10, 9],
           "value_hidden": [8, 7]}
    cases = [make_case("ppo_gaussian_mlp", mlp, 1),
             make_case("ndp_ppo", ndp_spec(7, 2, [9, 8], [8, 6]), 2),
             make_case("ndp_ppo_hndp_terms", ndp_spec(7, 2, [9, 8], [8, 6], a_z=5.0), 3,
                       with_extras=True)]
    doc = {"what": "PPO minibatch loss terms and gradients from tools/peers/ppo_torch.py record "
                   "(float64, torch " + torch.__version__ + ")", "cases": cases}
    text = json.dumps(doc, indent=1)
    # One line per number list, so the file reads (and diffs) by field.
    text = re.sub(r"\[\s+([^\[\]{}]*?)\s+\]", lambda m: "[" + " ".join(m.group(1).split()) + "]",
                  text)
    with open(out, "w") as f:
        f.write(text + "\n")


# ------------------------------------------------------------------- bench --
def bench(kind, obs, act, threads, seconds, epochs, minibatches):
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    dtype = torch.float32
    spec = ({"kind": "gaussian_mlp", "observation_size": obs, "action_size": act,
             "hidden": [100, 100], "value_hidden": [100, 100]} if kind == "ppo"
            else dict(ndp_spec(obs, act, [100, 100], [100, 100], n_basis=5),
                      weight_scale=156.25))
    policy = Policy(spec, dtype)
    n = 10 * 50 // (spec["points"] if kind == "ndp" else 1)
    with torch.no_grad():
        obs_norm = torch.randn(n, obs)
        obs_raw = torch.randn(n, obs) * 0.5
        mean = policy.mean(obs_norm, obs_raw, loop=False)
        decision = mean + torch.randn(mean.shape)
        data = {"obs_norm": obs_norm, "obs_raw": obs_raw, "decision": decision,
                "old_log_prob": log_prob(mean, policy.log_std, decision),
                "advantage": torch.randn(n), "old_value": policy.value_net(obs_norm).squeeze(-1),
                "ret": torch.randn(n)}
    optimizer = torch.optim.Adam(policy.parameters(), lr=3e-4, eps=1e-5)
    size = n // minibatches
    sampler = torch.utils.data.BatchSampler(
        torch.utils.data.SubsetRandomSampler(range(n)), size, drop_last=True)

    def update():
        samples = 0
        for _ in range(epochs):
            for rows in sampler:
                b = {k: v[rows] for k, v in data.items()}
                mean = policy.mean(b["obs_norm"], b["obs_raw"], loop=False)
                values = policy.value_net(b["obs_norm"]).squeeze(-1)
                lp = log_prob(mean, policy.log_std, b["decision"])
                ratio = torch.exp(lp - b["old_log_prob"])
                surr1 = ratio * b["advantage"]
                surr2 = torch.clamp(ratio, 0.9, 1.1) * b["advantage"]
                action_loss = -torch.min(surr1, surr2).mean()
                v_clipped = b["old_value"] + (values - b["old_value"]).clamp(-0.1, 0.1)
                value_loss = 0.5 * torch.max((values - b["ret"]) ** 2,
                                             (v_clipped - b["ret"]) ** 2).mean()
                ent = entropy(policy.log_std)
                optimizer.zero_grad()
                (value_loss * 0.5 + action_loss - ent * 0.01).backward()
                torch.nn.utils.clip_grad_norm_(policy.parameters(), 0.5)
                optimizer.step()
                samples += len(rows)
        return samples

    update()  # warm-up
    done, t0, c0 = 0, time.perf_counter(), time.process_time()
    while time.perf_counter() - t0 < seconds:
        done += update()
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(json.dumps({"peer": f"pytorch {torch.__version__}", "kind": kind,
                      "samples_per_s": done / wall, "samples_per_cpu_s": done / cpu,
                      "threads": threads, "transitions": n, "minibatch": size}))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="mode", required=True)
    r = sub.add_parser("record")
    r.add_argument("out")
    b = sub.add_parser("bench")
    b.add_argument("--kind", choices=["ppo", "ndp"], default="ppo")
    b.add_argument("--obs", type=int, default=32)
    b.add_argument("--act", type=int, default=7)
    b.add_argument("--threads", type=int, default=1)
    b.add_argument("--seconds", type=float, default=3.0)
    b.add_argument("--epochs", type=int, default=10)
    b.add_argument("--minibatches", type=int, default=None)
    a = ap.parse_args()
    if a.mode == "record":
        record(a.out)
    else:
        mb = a.minibatches or (32 if a.kind == "ppo" else 6)
        bench(a.kind, a.obs, a.act, a.threads, a.seconds, a.epochs, mb)


if __name__ == "__main__":
    sys.exit(main())
