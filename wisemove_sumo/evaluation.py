"""Test episodes and their counts: an option on its own initial states (`evaluate_option`), the full
task with a high-level decider (`run_full_episode`, `evaluate_full_trial`), and their summaries
(outcome shares with Wilson 95 % intervals, metrics, mean and std over trials).

Long evaluations report each finished episode as it ends through callbacks (`progress`,
`on_episode`); what shows it (the CLI's progress bar, a worker's report to its parent) is the
caller's. Reporting never changes what runs: the same seeds give the same episodes in the same order.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

from wisemove_sumo import metrics as episode_metrics
from wisemove_sumo.backends import Controller
from wisemove_sumo.metrics import EpisodeMetrics, rate
from wisemove_sumo.options.base import Termination
from wisemove_sumo.options.option_env import OptionEnv
from wisemove_sumo.recording import Recorder
from wisemove_sumo.world import WorldConfig, WorldMix

if TYPE_CHECKING:
    from wisemove_sumo.shield import Shield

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
    intervals: dict[str, dict] = field(default_factory=dict)
    """Per outcome: its % of the episodes with the Wilson 95 % interval (`metrics.rate`)."""
    metrics: dict = field(default_factory=dict)
    """The episodes' metrics aggregated (`metrics.summarize`)."""
    episodes_detail: list[dict] = field(default_factory=list)
    """Per episode: seed, outcome and metrics (`metrics.EpisodeMetrics.result`); shielded, also
    `shield_interventions`."""
    shield: str | bool = False
    """The kind of shield the controller ran through (`wisemove_sumo.shield.ShieldWrapper`), False for none."""
    shield_interventions: int = 0
    """Steps in all episodes where the shield replaced the controller's action."""

    def as_dict(self) -> dict:
        return asdict(self)


def full_recording(record_dir: str | Path, seed: int) -> Path:
    """The recording (stem of its FCD and sidecar files) of the full-task episode `seed` in `record_dir`."""
    return Path(record_dir) / f"episode-{seed}"


def option_recording(record_dir: str | Path, option: str, seed: int) -> Path:
    """The recording (stem of its FCD and sidecar files) of an option's test episode `seed` in `record_dir`."""
    return Path(record_dir) / f"{option}-{seed}"


def evaluate_option(
    env: OptionEnv,
    controller: Controller,
    episodes: int = 100,
    seed: int = 0,
    record_dir: Path | None = None,
    progress: Callable[[int], None] | None = None,
    on_episode: Callable[[str], None] | None = None,
    shield: bool | str = False,
) -> OptionEvaluation:
    """Runs `episodes` episodes seeded seed, seed+1, ... and counts their endings.

    Args:
        record_dir: when given, every episode is recorded there (FCD + sidecar, see `wisemove_sumo.recording`).
        progress: called with the number of episodes done.
        on_episode: called after each episode with how it ended (one of FULL_OUTCOMES).
        shield: run the controller through a runtime shield (`shield.ShieldWrapper`): True or a kind's
            name (`shield.SHIELD_KINDS`; True is ours).
    """
    from wisemove_sumo.shield import ShieldWrapper
    from wisemove_sumo.shield.factory import shield_kind

    guard = shield_kind(shield)
    result = OptionEvaluation(env.option.name, episodes, seed, env.option.additional_ltl, shield=guard or False)
    stepper = ShieldWrapper(env, kind=guard) if guard else env
    causes: Counter[str] = Counter()
    for episode in range(episodes):
        obs, _ = stepper.reset(seed=seed + episode)
        interventions = 0
        accumulator = EpisodeMetrics(env.world)  # the episode's world (one of a mix's)
        accumulator.start()
        recorder = None
        if record_dir is not None:
            recorder = Recorder(
                env.world,
                option_recording(record_dir, env.option.name, seed + episode),
                seed=seed + episode,
                meta={"option": env.option.name},
            )
            recorder.start()
        while True:
            obs, _, terminated, truncated, info = stepper.step(controller.act(obs, env.world))
            accumulator.step(env.option.name)
            shielded = bool(info.get("shield_intervened", False))
            interventions += shielded
            if recorder is not None:
                recorder.record(option=env.option.name, shielded=shielded)
            if terminated or truncated:
                break
        if recorder is not None:
            recorder.finish()
        run = env.run
        termination = run.termination if run is not None else None  # reset() started the run
        if termination is None or run is None:
            raise RuntimeError(f"{env.option.name}: the episode ended without a termination")
        if termination is Termination.GOAL:
            kind = "success"
        elif termination is Termination.TIMEOUT:
            kind = "timeout"
        else:
            kind = FAILURE_KINDS[termination]
            causes[f"{termination.value}:{run.violated}" if run.violated else termination.value] += 1
        setattr(result, kind, getattr(result, kind) + 1)
        detail = {"seed": seed + episode, "outcome": kind, "metrics": accumulator.result()}
        if guard:
            detail["shield_interventions"] = interventions
            result.shield_interventions += interventions
        result.episodes_detail.append(detail)
        if on_episode is not None:
            on_episode(kind)
        if progress is not None:
            progress(episode + 1)
    result.causes = dict(sorted(causes.items()))
    result.intervals = {k: rate(getattr(result, k), episodes) for k in FULL_OUTCOMES}
    result.metrics = episode_metrics.summarize([e["metrics"] for e in result.episodes_detail])
    return result


FULL_OUTCOMES = ("success", "violation", "collision", "off_road", "timeout")
"""How an episode can end, in the order every report lists them."""


def run_full_episode(env, decider, seed: int, recorder_dir: Path | None = None) -> dict:
    """One full-task episode with a high-level decider; returns how it ended, the option timeline
    and the episode's metrics (`metrics.EpisodeMetrics`).

    The result names the violated rule and the option that was running when the episode ended;
    shielded, also the shield's counters (`shield_counts`).
    The env's `on_world_step` hook feeds the metrics (and the recorder) with the executed world
    steps (a planner's imagined ones never reach it; `HighLevelEnv`).
    """
    from wisemove_sumo.recording import Recorder

    observation, _ = env.reset(seed=seed)
    decider.reset()
    accumulator = EpisodeMetrics(env.world)
    accumulator.start()
    recorder = None
    if recorder_dir is not None:
        recorder = Recorder(env.world, full_recording(recorder_dir, seed), seed=seed, meta={"mode": env.graph.mode})
        recorder.start()

    def on_world_step(alias: str, shielded: bool) -> None:
        accumulator.step(alias)
        if recorder is not None:
            recorder.record(option=env.graph.nodes[alias].option, shielded=shielded)

    env.on_world_step = on_world_step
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
        "scenario": env.world.scenario_name,
        "outcome": kind,
        "world_outcome": outcome,
        "violated_rule": env.world.violated_rule,
        "option": timeline[-1] if timeline else None,
        "decisions": len(timeline),
        "dead_end": dead_end,
        "timeline": timeline,
        "time": env.world.time,
        "metrics": accumulator.result(),
        **(shield_counts(env.shield) if env.shield is not None else {}),
    }


def shield_counts(shield: Shield) -> dict[str, int]:
    """A shielded episode's counters: the steps the shield decided, those where it replaced the
    action (`shield_interventions`) and those with no safe action (`shield_no_safe`)."""
    return {
        "shield_steps": shield.episode_steps,
        "shield_interventions": shield.episode_interventions,
        "shield_no_safe": shield.episode_no_safe,
    }


def outcome_intervals(episodes: list[dict]) -> dict[str, dict]:
    """Per outcome: its % of the episodes with the Wilson 95 % interval (`metrics.rate`)."""
    counts = Counter(e["outcome"] for e in episodes)
    return {k: rate(counts.get(k, 0), len(episodes)) for k in FULL_OUTCOMES}


def summarize_episodes(episodes: list[dict]) -> dict:
    """The episodes' outcome % with Wilson 95 % intervals and their metrics aggregated
    (episodes without metrics, from before they were recorded, are left out of the latter)."""
    return {
        "intervals": outcome_intervals(episodes),
        "metrics": episode_metrics.summarize([e["metrics"] for e in episodes if "metrics" in e]),
    }


def summarize_trial(episodes: list[dict]) -> dict:
    """Percentages of each outcome in one trial, and the failures by rule and option; with their
    Wilson 95 % intervals and the episodes' metrics aggregated (`summarize_episodes`)."""
    n = len(episodes)
    counts = Counter(e["outcome"] for e in episodes)
    causes = Counter(
        f"{e['outcome']}:{e['violated_rule'] or '-'}@{e['option']}" for e in episodes if e["outcome"] != "success"
    )
    scenarios = {e.get("scenario") for e in episodes}
    return {
        "episodes": n,
        "scenario": scenarios.pop() if len(scenarios) == 1 else sorted(map(str, scenarios)),
        **{k: 100.0 * counts.get(k, 0) / n for k in FULL_OUTCOMES},
        "causes": dict(causes),
        **summarize_episodes(episodes),
        **shield_totals(episodes),
    }


def shield_totals(episodes: list[dict]) -> dict:
    """The shield's counters (`shield_counts`) summed over the episodes that have them, with the
    share of steps where it replaced the action (`shield_intervention_percent`) and the episodes
    with a step of no safe action (`shield_episodes_no_safe`); {} when none was shielded. Episodes
    from before the steps were counted give `shield_interventions` only."""
    shielded = [e for e in episodes if "shield_interventions" in e]
    if not shielded:
        return {}
    totals = {"shield_interventions": sum(e["shield_interventions"] for e in shielded)}
    if all("shield_steps" in e for e in shielded):
        totals["shield_steps"] = steps = sum(e["shield_steps"] for e in shielded)
        totals["shield_intervention_percent"] = 100.0 * totals["shield_interventions"] / max(steps, 1)
        totals["shield_no_safe"] = sum(e["shield_no_safe"] for e in shielded)
        totals["shield_episodes_no_safe"] = sum(e["shield_no_safe"] > 0 for e in shielded)
    return totals


def evaluate_full_trial(
    graph: str,
    mode: str,
    seeds: list[int],
    mcts: dict | None = None,
    record_dir: str | None = None,
    model: str | None = None,
    on_episode: Callable[[dict], None] | None = None,
    scenario: str | WorldConfig | WorldMix | None = None,
    shield: bool | str | None = None,
) -> list[dict]:
    """One trial of full-task episodes in this process (a worker of `evaluate_full_trials`).

    `model` overrides the graph's high-level policy (for evaluating a fresh training run);
    `on_episode` is called with each episode's result as it ends; `scenario` (a name of the suite,
    a scenario file's path, a WorldConfig, or a WorldMix: each episode in one of its worlds) sets
    the world (default: `WorldConfig()`, the paper's);
    `shield` runs every world step through a runtime shield: True or a kind's name
    (`shield.SHIELD_KINDS`; True is ours), False, or None for the graph's `"shield"` field.
    """
    from wisemove_sumo.deciders import make_decider
    from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
    from wisemove_sumo.json_config import from_mapping
    from wisemove_sumo.planner import MCTSConfig
    from wisemove_sumo.world.scenarios import load_scenario

    config = load_scenario(scenario).config if isinstance(scenario, str) else scenario
    env = HighLevelEnv(graph, config=config, shield=shield)
    if model is not None:
        env.graph = replace(env.graph, high_level_policy=model)
    decider = None
    try:
        decider = make_decider(env, mode, from_mapping(MCTSConfig, mcts) if mcts else None)
        episodes = []
        for seed in seeds:
            episodes.append(run_full_episode(env, decider, seed, Path(record_dir) if record_dir else None))
            if on_episode is not None:
                on_episode(episodes[-1])
        return episodes
    finally:
        if decider is not None:
            decider.reset()  # releases MCTS snapshots
        env.close()


def aggregate_trials(trials: list[dict]) -> dict:
    """Mean and std over trials of each outcome percentage (the paper's Table 3 cells)."""
    import statistics

    out = {}
    for key in FULL_OUTCOMES:
        values = [t[key] for t in trials]
        out[key] = {"mean": statistics.fmean(values), "std": statistics.pstdev(values) if len(values) > 1 else 0.0}
    return out
