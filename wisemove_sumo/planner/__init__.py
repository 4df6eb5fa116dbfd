"""MCTS over options, on a world cloned by SUMO snapshots."""

from wisemove_sumo.planner.search import MCTS, MCTSConfig, q_prior, uniform_prior
from wisemove_sumo.planner.tree import SearchNode

__all__ = ["MCTS", "MCTSConfig", "SearchNode", "q_prior", "uniform_prior"]
