"""The high level of the hierarchy: the options graph, the env that chooses options, the manual rules.

`HighLevel-v0` runs one option of the graph to its termination per step (paper, section 3.3);
who chooses is the graph's mode: a DQN (`rl`), tree search (`mcts`, in `planner`) or the graph's
own propositional rules (`manual`).
"""

from wisemove_sumo.hierarchy.graph import (
    OptionNode,
    OptionsGraph,
    Rule,
    RuleBook,
    graph_from_mapping,
    graph_to_mapping,
    load_graph,
)
from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
from wisemove_sumo.hierarchy.manual import ManualPolicy

__all__ = [
    "HighLevelEnv",
    "ManualPolicy",
    "OptionNode",
    "OptionsGraph",
    "Rule",
    "RuleBook",
    "graph_from_mapping",
    "graph_to_mapping",
    "load_graph",
]
