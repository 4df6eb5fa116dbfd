"""MCTS over options on SUMO snapshots (paper, section 3).

PUCT (as in AlphaZero) with the high-level policy's Q-values as prior, only available options
expanded. An edge runs its option with its low-level policy in the world restored from the parent
node's snapshot; the child keeps its own snapshot. A new leaf is valued by a rollout of the
high-level policy for `rollout_depth` decisions (default 0: the leaf's own edge alone): +1 if the
episode then succeeds, -1 on a violation, collision or leaving the road, else a progress value in
[0, 0.5]. After the search the world is put back at the root and the chosen option is executed
there, so what happens is exactly what the planner simulated (the restored world is canonical).

Why no rollout by default: the two-decision rollout tripled the world steps of a decision, and on
1,600 development episodes (seeds from 9,000,000 and 10,000,000: `rush`, `mixed` and `reckless`
with the paper's models, `rush` and `two-way-stop-dense` with the suite's) dropping it changed the
options chosen in 9-18 % of them but no success: the same episodes succeeded, and of the failures
one turned from a violation into a collision. The tree finds the failures a rollout would; most
simulations end on a terminal node.

Budget: the target is a 100-simulation decision (the default) in at most 0.1 s
(`python -m wisemove_sumo bench mcts --simulations 100`); docs/options.md has the measured figures
and what bounds them. An expansion costs a restore (SUMO's `loadState`, about 1.5 ms), its option
run and a snapshot. Rollout states are not kept as edges for later: a world that runs on after an
option is not the one restored from the snapshot taken there (SUMO's state file leaves out the
junction's record of approaching vehicles; docs/world.md), so only an edge run from its parent's
snapshot is what executing the option from there gives.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypedDict

import numpy as np

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
from wisemove_sumo.planner.tree import SearchNode
from wisemove_sumo.world import Outcome

Policy = Callable[[HighLevelEnv, np.ndarray], int | None]
"""High-level policy for rollouts: (env, observation) -> option index (None: no option applies)."""
Prior = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""(observation, mask) -> prior probabilities over options."""

FAILURES = (Outcome.VIOLATION, Outcome.COLLISION, Outcome.OFF_ROAD)


class SearchStats(TypedDict, total=False):
    """What the last `MCTS.decide` did (`MCTS.last_stats`; empty before the first search)."""

    simulations: int
    seconds: float
    q: list[float]
    """Mean value of each option at the root (0 where never tried), rounded to 3 decimals."""
    visits: list[int]
    """Visits of each option at the root."""


@dataclass(frozen=True)
class MCTSConfig:
    """Search budget and constants."""

    simulations: int = 100
    """Simulations per decision (the budget when `time_budget` is None)."""
    time_budget: float | None = None
    """Seconds per decision; stops early when reached (with at least one simulation)."""
    c_puct: float = 1.25
    """Exploration constant (AlphaZero's default)."""
    rollout_depth: int = 0
    """High-level decisions of the rollout that values a new leaf (0: the leaf's own edge only)."""
    prior_temperature: float = 1.0
    """Softmax temperature on the Q-values that make the prior [reward units]."""
    reuse_tree: bool = True

    def __post_init__(self) -> None:
        if self.simulations < 1 or self.rollout_depth < 0 or self.c_puct <= 0:
            raise ConfigError(f"MCTSConfig: simulations >= 1, rollout_depth >= 0, c_puct > 0; got {self}.")


def uniform_prior(observation: np.ndarray, mask: np.ndarray) -> np.ndarray:
    return mask / max(mask.sum(), 1)


def q_prior(q_values: Callable[[np.ndarray], np.ndarray], temperature: float = 1.0) -> Prior:
    """Softmax of Q-values (observation -> one per option, e.g. `masked_dqn.q_function(policy)`)
    over the available options."""

    def prior(observation: np.ndarray, mask: np.ndarray) -> np.ndarray:
        q = np.where(mask, q_values(observation), -np.inf)
        z = np.exp((q - q[mask].max()) / temperature) if mask.any() else np.zeros_like(q)
        return z / z.sum() if z.sum() > 0 else z

    return prior


class MCTS:
    """Plans one high-level decision at a time in `env` (see module docstring)."""

    def __init__(
        self, env: HighLevelEnv, rollout_policy: Policy, prior: Prior = uniform_prior, config: MCTSConfig | None = None
    ):
        self.env = env
        self.rollout_policy = rollout_policy
        self.prior = prior
        self.config = config or MCTSConfig()
        self.root: SearchNode | None = None
        self.last_stats: SearchStats = {}

    # -- public ---------------------------------------------------------------------------------
    def decide(self, observation: np.ndarray) -> int | None:
        """The option to run now (None if none is available); leaves the env exactly as it was."""
        env = self.env
        mask = env.action_mask()
        if not mask.any():
            return None
        if self.root is None or self.root.snapshot is None:
            self.root = self._node(observation, mask, terminal_value=None, reward=0.0)
        root = self.root
        start = time.perf_counter()
        done = 0
        budget = self.config.time_budget
        with env.imagined():
            while done < self.config.simulations:
                self._simulate(root)
                done += 1
                if budget is not None and time.perf_counter() - start >= budget:
                    break
        env.restore(root.saved_state())
        best = max((a for a in range(len(mask)) if mask[a]), key=lambda a: (root.visits[a], root.q(a), -a))
        self.last_stats = {
            "simulations": done,
            "seconds": time.perf_counter() - start,
            "q": [round(root.q(a), 3) for a in range(len(mask))],
            "visits": list(root.visits),
        }
        return best

    def advance(self, action: int) -> None:
        """After `action` was executed from the root: keep its subtree as the next root (if reused)."""
        if self.root is None:
            return
        child = self.root.children.pop(action, None) if self.config.reuse_tree else None
        self.root.release()
        self.root = child

    def reset(self) -> None:
        """Drops the tree (a new episode)."""
        if self.root is not None:
            self.root.release()
        self.root = None

    # -- search ---------------------------------------------------------------------------------
    def _node(
        self, observation: np.ndarray, mask: np.ndarray, terminal_value: float | None, reward: float
    ) -> SearchNode:
        env = self.env
        prior = self.prior(observation, mask) if mask.any() else np.zeros(len(mask))
        snapshot = env.snapshot() if terminal_value is None else None
        return SearchNode(
            snapshot,
            tuple(bool(m) for m in mask),
            tuple(float(p) for p in prior),
            terminal_value=terminal_value,
            reward=reward,
        )

    def _select(self, node: SearchNode) -> int:
        sqrt_n = math.sqrt(node.total_visits + 1)
        c = self.config.c_puct
        best, best_score = -1, -math.inf
        for a, available in enumerate(node.mask):
            if not available:
                continue
            score = node.q(a) + c * node.prior[a] * sqrt_n / (1 + node.visits[a])
            if score > best_score:
                best, best_score = a, score
        return best

    def _simulate(self, root: SearchNode) -> None:
        path: list[tuple[SearchNode, int]] = []
        node = root
        while True:
            action = self._select(node)
            if action < 0:  # no available option here: a dead end counts as failure
                value = -1.0
                break
            path.append((node, action))
            child = node.children.get(action)
            if child is None:
                child, value = self._expand(node, action)
                node.children[action] = child
                break
            if child.terminal_value is not None:
                value = child.terminal_value
                break
            node = child
        for parent, action in path:
            parent.record(action, value)

    def _expand(self, node: SearchNode, action: int) -> tuple[SearchNode, float]:
        """Runs `action` from `node`'s state; returns the child and the value of its rollout."""
        env = self.env
        env.restore(node.saved_state())
        s_start = env.world.ego_view.s
        observation, _, terminated, truncated, info = env.step(action)
        outcome = env.world.outcome
        if terminated or truncated:
            value = self._terminal_value(outcome, s_start)
            return self._node(observation, np.zeros(len(node.mask), dtype=bool), value, value), value
        child = self._node(observation, info["action_mask"], None, 0.0)  # the mask step just computed
        return child, self._rollout(observation, s_start)

    def _rollout(self, observation: np.ndarray, s_start: float) -> float:
        env = self.env
        depth = self.config.rollout_depth
        for i in range(depth):
            action = self.rollout_policy(env, observation)
            if action is None:
                return -1.0
            if i < depth - 1:
                observation, _, terminated, truncated, _ = env.step(action)
            else:  # the last decision: only the outcome and the progress are read, not the observation
                _, terminated, truncated, _ = env.run_option(action)
            if terminated or truncated:
                return self._terminal_value(env.world.outcome, s_start)
        return self._progress(s_start)

    def _terminal_value(self, outcome: Outcome, s_start: float) -> float:
        if outcome is Outcome.SUCCESS:
            return 1.0
        if outcome in FAILURES:
            return -1.0
        return self._progress(s_start)

    def _progress(self, s_start: float) -> float:
        """Fraction of the remaining way to the goal covered since `s_start`, times 0.5."""
        view = self.env.world.ego_view
        goal_s = view.route.goal_line
        remaining = max(goal_s - s_start, 1.0)
        return 0.5 * max(0.0, min(1.0, (view.s - s_start) / remaining))
