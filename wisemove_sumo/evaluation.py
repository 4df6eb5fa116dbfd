"""Evaluating controllers: an option on its own initial states, counted by how each episode ended."""

from __future__ import annotations

from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable

from wisemove_sumo.backends.base import Controller
from wisemove_sumo.options.base import Termination
from wisemove_sumo.options.option_env import OptionEnv
from wisemove_sumo.world.recording import Recorder

FAILURE_KINDS = {
    Termination.VIOLATION: "violation",
    Termination.PRECONDITION: "violation",
    Termination.TRAFFIC_VIOLATION: "violation",
    Termination.COLLISION: "collision",
    Termination.OFF_ROAD: "off_road",
}


@dataclass
class OptionEvaluation:
    """Counts over `episodes` test episodes of one option."""

    option: str
    episodes: int
    seed: int
    additional_ltl: bool
    success: int = 0
    violation: int = 0
    collision: int = 0
    off_road: int = 0
    timeout: int = 0
    causes: dict[str, int] = field(default_factory=dict)
    """Failures by termination and violated property, e.g. "violation:keep_distance"."""

    def as_dict(self) -> dict:
        return asdict(self)


def evaluate_option(env: OptionEnv, controller: Controller, episodes: int = 100, seed: int = 0,
                    record_dir: Path | None = None, progress: Callable[[int], None] | None = None) -> OptionEvaluation:
    """Runs `episodes` episodes seeded seed, seed+1, ... and counts their endings.

    Args:
        record_dir: when given, every episode is recorded there (FCD + sidecar, see world.recording).
        progress: called with the number of episodes done.
    """
    result = OptionEvaluation(env.option.name, episodes, seed, env.option.additional_ltl)
    causes: Counter[str] = Counter()
    for episode in range(episodes):
        obs, _ = env.reset(seed=seed + episode)
        recorder = None
        if record_dir is not None:
            recorder = Recorder(env.world, Path(record_dir) / f"{env.option.name}-{seed + episode}", seed=seed + episode,
                                meta={"option": env.option.name})
            recorder.start()
        while True:
            obs, _, terminated, truncated, info = env.step(controller.act(obs, env.world))
            if recorder is not None:
                recorder.record(option=env.option.name)
            if terminated or truncated:
                break
        if recorder is not None:
            recorder.finish()
        termination = env.run.termination
        if termination is Termination.GOAL:
            result.success += 1
        elif termination is Termination.TIMEOUT:
            result.timeout += 1
        else:
            setattr(result, FAILURE_KINDS[termination], getattr(result, FAILURE_KINDS[termination]) + 1)
            causes[f"{termination.value}:{env.run.violated}" if env.run.violated else termination.value] += 1
        if progress is not None:
            progress(episode + 1)
    result.causes = dict(sorted(causes.items()))
    return result
