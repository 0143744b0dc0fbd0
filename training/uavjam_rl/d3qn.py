"""D3QN / DDQN / DQN agent of the typical UAV (paper Section III-C, Algorithm 1).

CleanRL-style: one file holds the Q-network, the replay buffer, the TD target and the
gradient step. The training loop is `uavjam_rl.train`; evaluation is `uavjam_rl.evaluate`.

Network (paper Section VI): MLP with hidden sizes (256, 256, 128), each layer
Linear -> BatchNorm1d -> ReLU, then a head:
  * dueling (d3qn):  Q(s, a) = V(s) + A(s, a) - mean_a' A(s, a')
  * plain (dqn, ddqn): Q(s, a) = Linear(h)

Algorithms (`algo`):
  * dqn   plain head, target  r + gamma * max_a' Q_target(s', a')
  * ddqn  plain head, target  r + gamma * Q_target(s', argmax_a' Q_online(s', a'))
  * d3qn  dueling head, double target as ddqn

Batch-norm: eval mode (running statistics) when acting and when computing targets
(online and target net alike); train mode only for the forward pass of the gradient step.
The greedy action is argmax_a Q = argmax_a A for the dueling head (the value and the
mean do not depend on a), which is what the onboard export uses.

Loss: Huber (smooth L1, delta 1) by default; "mse" gives the paper's squared loss
(Algorithm 1). Why Huber: returns here reach ~100 (goal 20, data ~75), so early TD
errors are tens of units and a squared loss gives gradients proportional to them; with
Adam at 3e-4 that makes the first thousands of updates noisy and lets a few large
errors (collision, goal) dominate the batch. Huber is the DQN-standard remedy (Mnih
et al. 2015 clip the error term to [-1, 1], which is the Huber gradient). Both are
selectable and recorded in the config.

Optimiser: Adam, lr 3e-4, L2 regulariser 1e-4 as Adam's (coupled) weight decay on all
parameters, as a Keras/TF kernel regulariser of 1e-4 adds lambda * ||w||^2 to the loss
(up to the factor 2, which we do not reproduce).
"""
from __future__ import annotations

import dataclasses
from typing import Any, Mapping, Sequence

import numpy as np
import numpy.typing as npt
import torch
import torch.nn.functional as F
from torch import nn

ALGOS = ("dqn", "ddqn", "d3qn")
LOSSES = ("huber", "mse")


@dataclasses.dataclass
class AgentConfig:
    """Hyper-parameters of the agent (the paper's values where it gives them)."""

    algo: str = "d3qn"
    hidden: tuple[int, ...] = (256, 256, 128)
    lr: float = 3e-4
    weight_decay: float = 1e-4      # paper: "regularization parameter 0.0001"
    batch_size: int = 256
    gamma: float = 0.99             # not given by the paper
    loss: str = "huber"             # paper: squared TD error; see the module docstring
    grad_clip: float = 10.0         # max gradient norm (0: off); not in the paper
    target_sync: int = 1000         # gradient updates between hard target syncs (paper: N_r)
    buffer_capacity: int = 1_000_000
    n_step: int = 1                 # n-step returns (paper: 1); the target bootstraps with gamma**n
    margin: float = 0.8             # large-margin loss's margin (DQfD), used with demonstrations only

    def __post_init__(self) -> None:
        if self.algo not in ALGOS:
            raise ValueError(f"algo must be one of {ALGOS}, got {self.algo!r}")
        if self.loss not in LOSSES:
            raise ValueError(f"loss must be one of {LOSSES}, got {self.loss!r}")
        self.hidden = tuple(int(h) for h in self.hidden)
        if self.n_step < 1:
            raise ValueError(f"n_step must be >= 1, got {self.n_step}")
        if not self.hidden or min(self.hidden) <= 0:
            raise ValueError(f"hidden sizes must be positive, got {self.hidden}")

    @property
    def dueling(self) -> bool:
        return self.algo == "d3qn"

    @property
    def double(self) -> bool:
        return self.algo in ("ddqn", "d3qn")


# ---------------------------------------------------------------- network

class QNetwork(nn.Module):
    """MLP body (Linear -> BatchNorm1d -> ReLU per hidden layer) and a plain or dueling head."""

    def __init__(self, obs_size: int, n_actions: int, hidden: Sequence[int] = (256, 256, 128),
                 dueling: bool = True) -> None:
        super().__init__()
        self.obs_size, self.n_actions = int(obs_size), int(n_actions)
        self.hidden, self.dueling = tuple(int(h) for h in hidden), bool(dueling)
        layers: list[nn.Module] = []
        width = self.obs_size
        for h in self.hidden:
            layers += [nn.Linear(width, h), nn.BatchNorm1d(h), nn.ReLU()]
            width = h
        self.body = nn.Sequential(*layers)
        if self.dueling:
            self.value = nn.Linear(width, 1)
            self.advantage = nn.Linear(width, self.n_actions)
        else:
            self.q = nn.Linear(width, self.n_actions)

    def heads(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Dueling head only: (V (B, 1), A (B, n_actions))."""
        if not self.dueling:
            raise RuntimeError("heads() is defined for the dueling head only")
        h = self.body(obs)
        return self.value(h), self.advantage(h)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        if self.dueling:
            v, a = self.heads(obs)
            return v + a - a.mean(dim=1, keepdim=True)
        return self.q(self.body(obs))

    def forward_bn(self, obs: torch.Tensor, bn_train: bool) -> torch.Tensor:
        """forward() with batch-norm forced to train (batch statistics, running statistics
        updated as nn.BatchNorm1d does) or eval (running statistics) mode, whatever the
        module's mode; the module's mode is not touched.

        Same arithmetic as forward() in that mode (tests/py/test_train.py checks it); the
        learner uses it because toggling nn.Module.train()/eval() on both nets per update
        cost about 6% of a training run in Python (profiled)."""
        h = obs
        mods = list(self.body)
        for i in range(0, len(mods), 3):
            lin, bn = mods[i], mods[i + 1]
            assert isinstance(lin, nn.Linear) and isinstance(bn, nn.BatchNorm1d)
            h = F.linear(h, lin.weight, lin.bias)
            if bn_train and bn.num_batches_tracked is not None:
                bn.num_batches_tracked.add_(1)
            h = F.relu(F.batch_norm(h, bn.running_mean, bn.running_var, bn.weight, bn.bias, bn_train,
                                    0.1 if bn.momentum is None else bn.momentum, bn.eps))
        if self.dueling:
            v, a = self.value(h), self.advantage(h)
            return v + a - a.mean(dim=1, keepdim=True)
        return self.q(h)

    def arch(self) -> dict[str, Any]:
        return {"obs_size": self.obs_size, "n_actions": self.n_actions,
                "hidden": list(self.hidden), "dueling": self.dueling}

    @classmethod
    def from_state_dict(cls, sd: Mapping[str, torch.Tensor]) -> QNetwork:
        """Rebuild the network from its own state dict (shapes give the architecture)."""
        lin = sorted({int(k.split(".")[1]) for k in sd if k.startswith("body.") and k.endswith(".weight")
                      and sd[k].dim() == 2})
        if not lin:
            raise ValueError("state dict has no body.<i>.weight linear layers")
        hidden = [int(sd[f"body.{i}.weight"].shape[0]) for i in lin]
        obs_size = int(sd[f"body.{lin[0]}.weight"].shape[1])
        dueling = "advantage.weight" in sd
        n_actions = int(sd["advantage.weight" if dueling else "q.weight"].shape[0])
        net = cls(obs_size, n_actions, hidden, dueling)
        net.load_state_dict(sd)
        return net


@torch.no_grad()
def greedy_actions(net: QNetwork, obs: npt.NDArray[np.float32] | torch.Tensor) -> npt.NDArray[np.int64]:
    """argmax_a Q(obs, a) with batch-norm in eval mode (the net's mode is not touched)."""
    x = torch.as_tensor(obs, dtype=torch.float32)
    return net.forward_bn(x, bn_train=False).argmax(dim=1).numpy()


# ---------------------------------------------------------------- replay

class ReplayBuffer:
    """Ring buffer of (obs, action, reward, next_obs, done) in float32 numpy arrays.

    Storage is allocated with np.zeros on the first `add` (pages are committed by the
    OS as they are written, so a large capacity costs memory only as it fills).
    `done` is 1 where the transition ended the episode and the target must not
    bootstrap.
    """

    def __init__(self, capacity: int, obs_size: int, seed: int = 0) -> None:
        if capacity <= 0:
            raise ValueError("capacity must be > 0")
        self.capacity, self.obs_size = int(capacity), int(obs_size)
        self.pos, self.size = 0, 0
        self.rng = np.random.default_rng(seed)
        self._alloc = False

    def _allocate(self) -> None:
        c, d = self.capacity, self.obs_size
        self.obs = np.zeros((c, d), np.float32)
        self.next_obs = np.zeros((c, d), np.float32)
        self.actions = np.zeros(c, np.int64)
        self.rewards = np.zeros(c, np.float32)
        self.dones = np.zeros(c, np.float32)
        self.expert = np.full(c, -1, np.int64)
        self._alloc = True

    def add(self, obs: npt.ArrayLike, actions: npt.ArrayLike, rewards: npt.ArrayLike,
            next_obs: npt.ArrayLike, dones: npt.ArrayLike, expert: npt.ArrayLike | None = None) -> None:
        """Add a batch of transitions (first axis: transitions). `expert`: a demonstrator's action
        for each obs (the label of the large-margin loss), -1 or None where there is none."""
        if not self._alloc:
            self._allocate()
        obs = np.asarray(obs, np.float32)
        n = obs.shape[0]
        if n > self.capacity:
            raise ValueError(f"batch of {n} transitions exceeds capacity {self.capacity}")
        idx = (self.pos + np.arange(n)) % self.capacity
        self.obs[idx] = obs
        self.next_obs[idx] = np.asarray(next_obs, np.float32)
        self.actions[idx] = np.asarray(actions, np.int64)
        self.rewards[idx] = np.asarray(rewards, np.float32)
        self.dones[idx] = np.asarray(dones, np.float32)
        self.expert[idx] = -1 if expert is None else np.asarray(expert, np.int64)
        self.pos = int((self.pos + n) % self.capacity)
        self.size = int(min(self.size + n, self.capacity))

    def sample(self, batch_size: int) -> dict[str, torch.Tensor]:
        """A uniform minibatch (with replacement) as torch tensors."""
        if self.size == 0:
            raise RuntimeError("sample from an empty replay buffer")
        idx = self.rng.integers(0, self.size, size=batch_size)
        return {
            "obs": torch.from_numpy(self.obs[idx]),
            "actions": torch.from_numpy(self.actions[idx]),
            "rewards": torch.from_numpy(self.rewards[idx]),
            "next_obs": torch.from_numpy(self.next_obs[idx]),
            "dones": torch.from_numpy(self.dones[idx]),
            "expert": torch.from_numpy(self.expert[idx]),
        }

    def __len__(self) -> int:
        return self.size


class NStepCollector:
    """Turns per-step vector transitions into n-step ones (n = 1 passes them through).

    Every env pushes one transition per step. Once an env holds n pending transitions the
    oldest is emitted as (s_t, a_t, sum_{j<n} gamma^j r_{t+j}, s_{t+n}, done=0); when an
    episode ends every pending transition of that env is emitted with the discounted sum up
    to the end, the final observation and done=1 (no bootstrap). The target then bootstraps
    with gamma**n.
    """

    def __init__(self, n: int, n_envs: int, obs_size: int, gamma: float) -> None:
        self.n, self.gamma = int(n), float(gamma)
        self.obs = np.zeros((self.n, n_envs, obs_size), np.float32)
        self.act = np.zeros((self.n, n_envs), np.int64)
        self.lab = np.full((self.n, n_envs), -1, np.int64)
        self.rew = np.zeros((self.n, n_envs), np.float64)
        self.count = np.zeros(n_envs, np.int64)
        self.t = 0

    def _ret(self, envs: npt.NDArray[np.int64], start: int) -> npt.NDArray[np.float64]:
        """Discounted reward sum from global step `start` to the current step, for `envs`."""
        out = np.zeros(envs.size, np.float64)
        for j in range(start, self.t + 1):
            out += self.gamma ** (j - start) * self.rew[j % self.n, envs]
        return out

    def push(self, obs: npt.ArrayLike, actions: npt.ArrayLike, rewards: npt.ArrayLike,
             next_obs: npt.ArrayLike, dones: npt.ArrayLike) -> tuple[npt.NDArray[Any], ...]:
        """Add one step of every env; returns (obs, actions, returns, next_obs, dones) ready to store."""
        return self.push_labeled(obs, actions, rewards, next_obs, dones, None)[:5]

    def push_labeled(self, obs: npt.ArrayLike, actions: npt.ArrayLike, rewards: npt.ArrayLike,
                     next_obs: npt.ArrayLike, dones: npt.ArrayLike, labels: npt.ArrayLike | None
                     ) -> tuple[npt.NDArray[Any], ...]:
        """push() with a label per obs (a demonstrator's action, -1: none) that travels with its
        obs; returns (obs, actions, returns, next_obs, dones, labels)."""
        lab = np.full(np.shape(actions), -1, np.int64) if labels is None else np.asarray(labels, np.int64)
        if self.n == 1:
            return (np.asarray(obs, np.float32), np.asarray(actions), np.asarray(rewards, np.float32),
                    np.asarray(next_obs, np.float32), np.asarray(dones, np.float32), lab)
        next_obs = np.asarray(next_obs, np.float32)
        dones = np.asarray(dones, np.bool_)
        k = self.t % self.n
        self.obs[k], self.act[k], self.rew[k], self.lab[k] = obs, actions, rewards, lab
        self.count += 1
        o_l, a_l, r_l, n_l, d_l, l_l = [], [], [], [], [], []
        full = np.flatnonzero((self.count == self.n) & ~dones)
        if full.size:
            s0 = self.t - self.n + 1
            o_l.append(self.obs[s0 % self.n, full])
            a_l.append(self.act[s0 % self.n, full])
            l_l.append(self.lab[s0 % self.n, full])
            r_l.append(self._ret(full, s0))
            n_l.append(next_obs[full])
            d_l.append(np.zeros(full.size, np.float32))
            self.count[full] -= 1
        for e in np.flatnonzero(dones):
            c = int(self.count[e])
            ee = np.array([e])
            for s0 in range(self.t - c + 1, self.t + 1):
                o_l.append(self.obs[s0 % self.n, ee])
                a_l.append(self.act[s0 % self.n, ee])
                l_l.append(self.lab[s0 % self.n, ee])
                r_l.append(self._ret(ee, s0))
                n_l.append(next_obs[ee])
                d_l.append(np.ones(1, np.float32))
            self.count[e] = 0
        self.t += 1
        if not o_l:
            d = self.obs.shape[2]
            return (np.zeros((0, d), np.float32), np.zeros(0, np.int64), np.zeros(0, np.float32),
                    np.zeros((0, d), np.float32), np.zeros(0, np.float32), np.zeros(0, np.int64))
        return (np.concatenate(o_l), np.concatenate(a_l), np.concatenate(r_l).astype(np.float32),
                np.concatenate(n_l), np.concatenate(d_l), np.concatenate(l_l))


# ---------------------------------------------------------------- learning

@torch.no_grad()
def td_target(online: QNetwork, target: QNetwork, rewards: torch.Tensor, next_obs: torch.Tensor,
              dones: torch.Tensor, gamma: float, double: bool) -> torch.Tensor:
    """y = r + gamma * (1 - done) * Q_target(s', a*), both nets with batch-norm in eval mode.

    a* = argmax_a' Q_online(s', a') (double) or argmax_a' Q_target(s', a') (max target).
    The nets' modes are not touched (QNetwork.forward_bn).
    """
    q_next_target = target.forward_bn(next_obs, bn_train=False)
    if double:
        a_star = online.forward_bn(next_obs, bn_train=False).argmax(dim=1, keepdim=True)
    else:
        a_star = q_next_target.argmax(dim=1, keepdim=True)
    q_next = q_next_target.gather(1, a_star).squeeze(1)
    return rewards + gamma * (1.0 - dones) * q_next


def margin_loss(q_all: torch.Tensor, expert: torch.Tensor, margin: float) -> torch.Tensor:
    """DQfD's supervised large-margin loss, mean over the rows with expert >= 0 (0 if none):
    max_a [Q(s, a) + margin * (a != a_E)] - Q(s, a_E), which is >= 0 and 0 exactly when
    Q(s, a_E) exceeds every other action's Q by at least the margin."""
    rows = expert >= 0
    if not bool(rows.any()):
        return q_all.sum() * 0.0
    q = q_all[rows]
    a_e = expert[rows].view(-1, 1)
    bonus = torch.full_like(q, float(margin)).scatter_(1, a_e, 0.0)
    return ((q + bonus).max(dim=1).values - q.gather(1, a_e).squeeze(1)).mean()


class Agent:
    """Online and target Q-networks, the optimiser, and the gradient step."""

    def __init__(self, obs_size: int, n_actions: int, cfg: AgentConfig) -> None:
        self.cfg = cfg
        self.q = QNetwork(obs_size, n_actions, cfg.hidden, cfg.dueling)
        self.target = QNetwork(obs_size, n_actions, cfg.hidden, cfg.dueling)
        self.target.load_state_dict(self.q.state_dict())
        self.target.eval()
        # fused: one kernel over all parameters (profiled: Adam's per-tensor Python loop was
        # ~10% of an update); same update rule as the default implementation.
        self.opt = torch.optim.Adam(self.q.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay, fused=True)
        self.updates = 0

    def act(self, obs: npt.NDArray[np.float32], epsilon: float, rng: np.random.Generator
            ) -> npt.NDArray[np.int64]:
        """epsilon-greedy per row: greedy (batch-norm eval) unless a uniform draw <= epsilon."""
        actions = greedy_actions(self.q, obs)
        explore = rng.random(actions.shape[0]) <= epsilon
        if explore.any():
            actions[explore] = rng.integers(0, self.q.n_actions, size=int(explore.sum()))
        return actions

    def loss(self, batch: Mapping[str, torch.Tensor], margin_weight: float = 0.0
             ) -> tuple[torch.Tensor, torch.Tensor]:
        """(TD loss with the online net in train mode, mean Q(s, a)). Targets: eval mode.

        margin_weight > 0 adds DQfD's large-margin term (Hester et al. 2018) over the rows that
        carry a demonstrator's action a_E (batch["expert"] >= 0):
            margin_weight * mean( max_a [Q(s, a) + m * (a != a_E)] - Q(s, a_E) ),  m = cfg.margin
        which pushes Q(s, a_E) above every other action's Q by m; at 0 the loss is the plain TD loss."""
        y = td_target(self.q, self.target, batch["rewards"], batch["next_obs"], batch["dones"],
                      self.cfg.gamma ** self.cfg.n_step, self.cfg.double)
        q_all = self.q.forward_bn(batch["obs"], bn_train=True)
        q_sa = q_all.gather(1, batch["actions"].view(-1, 1)).squeeze(1)
        if self.cfg.loss == "mse":
            loss = F.mse_loss(q_sa, y)
        else:
            loss = F.smooth_l1_loss(q_sa, y)
        if margin_weight > 0.0 and "expert" in batch:
            loss = loss + margin_weight * margin_loss(q_all, batch["expert"], self.cfg.margin)
        return loss, q_sa.detach().mean()

    def update(self, batch: Mapping[str, torch.Tensor], margin_weight: float = 0.0) -> tuple[float, float]:
        """One gradient step; hard target sync every cfg.target_sync updates. Returns (loss, mean Q)."""
        loss, q_mean = self.loss(batch, margin_weight)
        self.opt.zero_grad(set_to_none=True)
        loss.backward()
        if self.cfg.grad_clip > 0:
            nn.utils.clip_grad_norm_(self.q.parameters(), self.cfg.grad_clip, foreach=True)
        self.opt.step()
        self.updates += 1
        if self.updates % self.cfg.target_sync == 0:
            self.sync_target()
        return float(loss.item()), float(q_mean.item())

    def sync_target(self) -> None:
        self.target.load_state_dict(self.q.state_dict())

    def state(self) -> dict[str, Any]:
        """Everything but the replay buffer (for checkpoints)."""
        return {"q": self.q.state_dict(), "target": self.target.state_dict(),
                "opt": self.opt.state_dict(), "updates": self.updates,
                "config": dataclasses.asdict(self.cfg)}

    def load_state(self, st: Mapping[str, Any]) -> None:
        self.q.load_state_dict(st["q"])
        self.target.load_state_dict(st["target"])
        self.opt.load_state_dict(st["opt"])
        self.updates = int(st["updates"])
