#!/usr/bin/env python3
"""learning/maddpg.cpp's MADDPG in PyTorch: the baselines of `wire bench`.

usage: maddpg_reference.py [UPDATES] [THREADS]   prints "ms/update X"
       maddpg_reference.py train SCENARIO EPISODES ENVS THREADS WARMUP
                                                  prints "env_steps_per_s X"

The first is learning.maddpg_update's baseline (one update, the same
networks, batch and steps as BM_MaddpgUpdate). The second,
python.training_throughput's, trains on a wire scenario end to end through
the Python binding (wire.VecEnv, PYTHONPATH=build/python) as `wire train`
does with the same config: the actors' grid CNN and MLP, masked Gumbel-softmax
exploration, a replay of uint8 grids, an update every 100 transitions once
WARMUP are stored.

3 agents of MPE spread: actors 18 -> 64 -> 64 -> 5, critics 54 + 15 -> 64 ->
64 -> 1, batch 1024; each update: target actions (Gumbel-softmax of the
target actors), then per agent a critic step and an actor step (Adam,
per-tensor gradient clipping at 0.5), then soft target updates (tau 0.01).
"""
import copy
import sys
import time

import torch
import torch.nn as nn

N, A, V, B, H = 3, 5, 18, 1024, 64
S = N * V


def mlp(i, o):
    return nn.Sequential(nn.Linear(i, H), nn.ReLU(), nn.Linear(H, H), nn.ReLU(), nn.Linear(H, o))


def gumbel_softmax(logits):
    u = torch.rand_like(logits).clamp(1e-10, 1 - 1e-7)
    return torch.softmax(logits - torch.log(-torch.log(u)), -1)


def step(opt, net, loss):
    opt.zero_grad()
    loss.backward()
    for p in net.parameters():
        torch.nn.utils.clip_grad_norm_(p, 0.5)
    opt.step()


class Actor(nn.Module):
    """learning/maddpg.cpp's ActorImpl: grid CNN -> hidden, joined with the vector part."""

    def __init__(self, c, g, v, h, a):
        super().__init__()
        half = (g + 1) // 2
        self.conv1 = nn.Conv2d(c, 16, 3, padding=1)
        self.conv2 = nn.Conv2d(16, 32, 3, stride=2, padding=1)
        self.grid_fc = nn.Linear(32 * half * half, h)
        self.fc1, self.fc2, self.out = nn.Linear(h + v, h), nn.Linear(h, h), nn.Linear(h, a)

    def forward(self, grid, vec):
        x = torch.relu(self.conv2(torch.relu(self.conv1(grid))))
        x = torch.cat([torch.relu(self.grid_fc(x.flatten(1))), vec], 1)
        return self.out(torch.relu(self.fc2(torch.relu(self.fc1(x)))))


def train(scenario, episodes, envs, threads, warmup, capacity=100_000, batch=B, update_every=100):
    import numpy as np
    import wire
    torch.set_num_threads(threads)
    torch.manual_seed(1)
    vec = wire.VecEnv(scenario, envs, threads, seed=1)
    s = vec.shapes
    n, a, v, st, c, g = s["agents"], s["actions"], s["vector_size"], s["state_size"], s["channels"], s["grid"]
    actors = [Actor(c, g, v, H, a) for _ in range(n)]
    critics = [mlp(st + n * a, 1) for _ in range(n)]
    t_actors, t_critics = copy.deepcopy(actors), copy.deepcopy(critics)
    a_opt = [torch.optim.Adam(x.parameters(), 1e-2) for x in actors]
    c_opt = [torch.optim.Adam(x.parameters(), 1e-2) for x in critics]
    R = {"grid": np.zeros((capacity, n, c, g, g), np.uint8), "vec": np.zeros((capacity, n, v), np.float32),
         "mask": np.zeros((capacity, n, a), np.bool_), "state": np.zeros((capacity, st), np.float32),
         "action": np.zeros((capacity, n, a), np.float32), "reward": np.zeros((capacity, n), np.float32),
         "not_done": np.zeros(capacity, np.float32)}
    for k in ("grid", "vec", "mask", "state"):
        R["next_" + k] = np.zeros_like(R[k])
    rng = np.random.default_rng(1)

    def logits_of(nets, i, grid, vec_part, mask):
        return nets[i](grid[:, i], vec_part[:, i]).masked_fill(~mask[:, i], float("-inf"))

    def update():
        idx = torch.from_numpy(rng.integers(0, size, batch))
        t = {k: torch.from_numpy(x)[idx] for k, x in R.items()}
        grid, ngrid = t["grid"].float() / 255, t["next_grid"].float() / 255
        with torch.no_grad():
            na = torch.stack([gumbel_softmax(logits_of(t_actors, i, ngrid, t["next_vec"], t["next_mask"]))
                              for i in range(n)], 1).reshape(batch, n * a)
        flat = t["action"].reshape(batch, n * a)
        for i in range(n):
            with torch.no_grad():
                y = t["reward"][:, i] + 0.95 * t["not_done"] * \
                    t_critics[i](torch.cat([t["next_state"], na], 1)).squeeze(-1)
            q = critics[i](torch.cat([t["state"], flat], 1)).squeeze(-1)
            step(c_opt[i], critics[i], ((q - y) ** 2).mean())
            logits = logits_of(actors, i, grid, t["vec"], t["mask"])
            joint = t["action"].clone()
            joint[:, i] = gumbel_softmax(logits)
            allowed = t["mask"][:, i]
            reg = logits.masked_fill(~allowed, 0).pow(2).sum() / allowed.sum().clamp_min(1)
            loss = -critics[i](torch.cat([t["state"], joint.reshape(batch, n * a)], 1)).mean() + 1e-3 * reg
            step(a_opt[i], actors[i], loss)
        with torch.no_grad():
            for nets, targets in ((actors, t_actors), (critics, t_critics)):
                for x, tx in zip(nets, targets):
                    for p, tp in zip(x.parameters(), tx.parameters()):
                        tp.mul_(0.99).add_(p, alpha=0.01)

    grid, vector, mask = vec.reset()
    state = vec.state()
    size = head = transitions = next_update = done = steps = 0
    t0 = time.perf_counter()
    while done < episodes:
        rows = (np.arange(envs) + head) % capacity
        R["grid"][rows] = (grid * 255 + 0.5).astype(np.uint8)
        R["vec"][rows], R["mask"][rows], R["state"][rows] = vector, mask, state
        with torch.no_grad():
            g_t, v_t, m_t = torch.from_numpy(grid), torch.from_numpy(vector), torch.from_numpy(mask).bool()
            probs = torch.stack([gumbel_softmax(logits_of(actors, i, g_t, v_t, m_t)) for i in range(n)], 1)
        probs = probs.numpy()
        grid, vector, mask, reward, cost, terminated, truncated = vec.step_relaxed(probs)
        state = vec.state()
        ended = (terminated | truncated).astype(bool)
        fgrid, fvec, fmask, fstate = vec.final_obs
        R["action"][rows], R["reward"][rows], R["not_done"][rows] = probs, reward, 1.0 - terminated
        R["next_grid"][rows] = (np.where(ended[:, None, None, None, None], fgrid, grid) * 255 + 0.5).astype(np.uint8)
        R["next_vec"][rows] = np.where(ended[:, None, None], fvec, vector)
        R["next_mask"][rows] = np.where(ended[:, None, None], fmask, mask)
        R["next_state"][rows] = np.where(ended[:, None], fstate, state)
        head, size = (head + envs) % capacity, min(capacity, size + envs)
        transitions += envs
        steps += envs
        while size >= warmup and transitions >= next_update:
            update()
            next_update = transitions + update_every
        done += int(ended.sum())
    print("env_steps_per_s %.3f" % (steps / (time.perf_counter() - t0)))


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "train":
        scenario, episodes, envs, threads, warmup = sys.argv[2], *map(int, sys.argv[3:7])
        return train(scenario, episodes, envs, threads, warmup)
    updates = int(sys.argv[1]) if len(sys.argv) > 1 else 50
    torch.set_num_threads(int(sys.argv[2]) if len(sys.argv) > 2 else 1)
    torch.manual_seed(0)
    actors = [mlp(V, A) for _ in range(N)]
    critics = [mlp(S + N * A, 1) for _ in range(N)]
    t_actors, t_critics = copy.deepcopy(actors), copy.deepcopy(critics)
    a_opt = [torch.optim.Adam(a.parameters(), 1e-2) for a in actors]
    c_opt = [torch.optim.Adam(c.parameters(), 1e-2) for c in critics]
    obs, nobs = torch.randn(B, N, V), torch.randn(B, N, V)
    state, nstate = obs.reshape(B, S), nobs.reshape(B, S)
    act = torch.softmax(torch.randn(B, N, A), -1)
    rew, not_done = torch.randn(B, N), torch.ones(B)

    def update():
        with torch.no_grad():
            na = torch.cat([gumbel_softmax(t_actors[i](nobs[:, i])) for i in range(N)], 1)
        flat = act.reshape(B, N * A)
        for i in range(N):
            with torch.no_grad():
                y = rew[:, i] + 0.95 * not_done * t_critics[i](torch.cat([nstate, na], 1)).squeeze(-1)
            q = critics[i](torch.cat([state, flat], 1)).squeeze(-1)
            step(c_opt[i], critics[i], ((q - y) ** 2).mean())
            logits = actors[i](obs[:, i])
            joint = act.clone()
            joint[:, i] = gumbel_softmax(logits)
            loss = -critics[i](torch.cat([state, joint.reshape(B, N * A)], 1)).mean() + 1e-3 * (logits ** 2).mean()
            step(a_opt[i], actors[i], loss)
        with torch.no_grad():
            for nets, targets in ((actors, t_actors), (critics, t_critics)):
                for n, t in zip(nets, targets):
                    for p, tp in zip(n.parameters(), t.parameters()):
                        tp.mul_(0.99).add_(p, alpha=0.01)

    for _ in range(5):
        update()
    t0 = time.perf_counter()
    for _ in range(updates):
        update()
    print("ms/update %.4f" % ((time.perf_counter() - t0) * 1e3 / updates))


if __name__ == "__main__":
    main()
