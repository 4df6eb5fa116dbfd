"""Evaluating controllers: an option on its own initial states, counted by how each episode ended."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

from wisemove_sumo.backends import Controller
from wisemove_sumo.options.base import Termination
from wisemove_sumo.options.option_env import OptionEnv
from wisemove_sumo.recording import Recorder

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


def evaluate_option(
    env: OptionEnv,
    controller: Controller,
    episodes: int = 100,
    seed: int = 0,
    record_dir: Path | None = None,
    progress: Callable[[int], None] | None = None,
) -> OptionEvaluation:
    """Runs `episodes` episodes seeded seed, seed+1, ... and counts their endings.

    Args:
        record_dir: when given, every episode is recorded there (FCD + sidecar, see `wisemove_sumo.recording`).
        progress: called with the number of episodes done.
    """
    result = OptionEvaluation(env.option.name, episodes, seed, env.option.additional_ltl)
    causes: Counter[str] = Counter()
    for episode in range(episodes):
        obs, _ = env.reset(seed=seed + episode)
        recorder = None
        if record_dir is not None:
            recorder = Recorder(
                env.world,
                Path(record_dir) / f"{env.option.name}-{seed + episode}",
                seed=seed + episode,
                meta={"option": env.option.name},
            )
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


FULL_OUTCOMES = ("success", "violation", "collision", "off_road", "timeout")


def run_full_episode(env, decider, seed: int, recorder_dir: Path | None = None) -> dict:
    """One full-task episode with a high-level decider; returns how it ended and the option timeline.

    The result names the violated rule and the option that was running when the episode ended.
    """
    from wisemove_sumo.recording import Recorder

    observation, _ = env.reset(seed=seed)
    decider.reset()
    recorder = None
    if recorder_dir is not None:
        recorder = Recorder(env.world, Path(recorder_dir) / f"episode-{seed}", seed=seed, meta={"mode": env.graph.mode})
        recorder.start()
        env.on_world_step = lambda alias: recorder.record(option=env.graph.nodes[alias].option)
    timeline: list[str] = []
    dead_end = False
    try:
        while True:
            action = decider.decide(observation)
            if action is None:
                dead_end = True
                break
            observation, _, terminated, truncated, info = env.step(action)
            decider.executed(action)
            timeline.append(info["option"])
            if terminated or truncated:
                dead_end = info["dead_end"]
                break
    finally:
        env.on_world_step = None
        if recorder is not None:
            recorder.finish()
    outcome = env.world.outcome.value
    kind = {"success": "success", "violation": "violation", "collision": "collision", "off_road": "off_road"}.get(
        outcome, "timeout"
    )
    return {
        "seed": seed,
        "outcome": kind,
        "world_outcome": outcome,
        "violated_rule": env.world.violated_rule,
        "option": timeline[-1] if timeline else None,
        "decisions": len(timeline),
        "dead_end": dead_end,
        "timeline": timeline,
        "time": env.world.time,
    }


def summarize_trial(episodes: list[dict]) -> dict:
    """Percentages of each outcome in one trial, and the failures by rule and option."""
    n = len(episodes)
    counts = Counter(e["outcome"] for e in episodes)
    causes = Counter(
        f"{e['outcome']}:{e['violated_rule'] or '-'}@{e['option']}" for e in episodes if e["outcome"] != "success"
    )
    return {"episodes": n, **{k: 100.0 * counts.get(k, 0) / n for k in FULL_OUTCOMES}, "causes": dict(causes)}


def evaluate_full_trial(
    graph: str,
    mode: str,
    seeds: list[int],
    mcts: dict | None = None,
    record_dir: str | None = None,
    model: str | None = None,
) -> list[dict]:
    """One trial of full-task episodes in this process (a worker of `evaluate_full_trials`).

    `model` overrides the graph's high-level policy (for evaluating a fresh training run).
    """
    from wisemove_sumo.deciders import make_decider
    from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
    from wisemove_sumo.json_config import from_mapping
    from wisemove_sumo.planner import MCTSConfig

    env = HighLevelEnv(graph)
    if model is not None:
        env.graph = replace(env.graph, high_level_policy=model)
    decider = None
    try:
        decider = make_decider(env, mode, from_mapping(MCTSConfig, mcts) if mcts else None)
        return [run_full_episode(env, decider, seed, Path(record_dir) if record_dir else None) for seed in seeds]
    finally:
        if decider is not None:
            decider.reset()  # releases MCTS snapshots
        env.close()


def evaluate_full_trials(
    graph: str,
    mode: str,
    trial_seeds: list[list[int]],
    mcts: dict | None = None,
    record_dir: str | None = None,
    workers: int = 1,
    on_trial_done: Callable[[int], None] | None = None,
) -> list[list[dict]]:
    """Trials of full-task episodes, `workers` trials at once, each in a process of its own
    (libsumo runs one simulation per process); returns each trial's episodes in trial order."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    trials: list[list[dict]] = [[] for _ in trial_seeds]
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("forkserver")) as pool:
        futures = {
            pool.submit(evaluate_full_trial, graph, mode, seeds, mcts, record_dir): t
            for t, seeds in enumerate(trial_seeds)
        }
        for done, future in enumerate(as_completed(futures), 1):
            trials[futures[future]] = future.result()
            if on_trial_done is not None:
                on_trial_done(done)
    return trials


def aggregate_trials(trials: list[dict]) -> dict:
    """Mean and std over trials of each outcome percentage (the paper's Table 3 cells)."""
    import statistics

    out = {}
    for key in FULL_OUTCOMES:
        values = [t[key] for t in trials]
        out[key] = {"mean": statistics.fmean(values), "std": statistics.pstdev(values) if len(values) > 1 else 0.0}
    return out
