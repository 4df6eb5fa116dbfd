"""MCTS over options, on a world cloned by SUMO snapshots."""

from wisemove_sumo.planner.search import MCTS, MCTSConfig, q_prior, uniform_prior
from wisemove_sumo.planner.tree import Node

__all__ = ["MCTS", "MCTSConfig", "Node", "q_prior", "uniform_prior"]
