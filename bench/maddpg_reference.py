#!/usr/bin/env python3
"""The MADDPG update of learning/maddpg.cpp in PyTorch: the baseline of
`wire bench`'s learning.maddpg_update (the same networks, batch and steps).

usage: maddpg_reference.py [UPDATES] [THREADS]   prints "ms/update X"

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


def main():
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
