"""wisemove_sumo: safe hierarchical deep RL for autonomous driving (WiseMove) on Eclipse SUMO."""

from wisemove_sumo.envs import register_envs

__version__ = "0.1.0"

register_envs()
