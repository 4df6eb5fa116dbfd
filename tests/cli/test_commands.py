"""The command-line scripts end to end on tiny budgets (CleanRL-style), and their argument errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def script(name: str, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(ROOT / "scripts" / name), *args], capture_output=True, text=True, check=check, cwd=ROOT
    )


OUTCOMES = ("success", "violation", "collision", "off_road", "timeout")


def last_json(out: subprocess.CompletedProcess) -> dict:
    """The JSON object on stdout's last line (progress goes to stderr only)."""
    return json.loads(out.stdout.strip().splitlines()[-1])


def direct_option_evaluation(option: str, policy: str, episodes: int, seed: int = 1_000_000) -> dict:
    """`evaluate_option` called in this process on the seeds the CLI uses by default."""
    from wisemove_sumo.backends import controller_for
    from wisemove_sumo.evaluation import evaluate_option
    from wisemove_sumo.options.option_env import OptionEnv

    env = OptionEnv(option=option)
    try:
        return evaluate_option(env, controller_for(option, policy), episodes, seed).as_dict()
    finally:
        env.close()


@pytest.mark.slow
def test_low_level_training_saves_resumes_loads_and_evaluates(tmp_path):
    run_dir = tmp_path / "run"
    common = [
        "low-level",
        "--option",
        "Stop",
        "--seed",
        "3",
        "--run-dir",
        str(run_dir),
        "--no-progress-bar",
        "--eval-episodes",
        "3",
        "--checkpoint-every",
        "100",
    ]
    script("train.py", *common, "--steps", "300")
    config = json.loads((run_dir / "config.json").read_text())
    assert config["run"]["option"] == "Stop" and config["provenance"]["commit"]
    assert (run_dir / "model.zip").is_file() and list((run_dir / "tb").iterdir())
    evaluation = json.loads((run_dir / "evaluation.json").read_text())
    assert evaluation["evaluation"]["episodes"] == 3 and evaluation["resumed_from"] == 0
    trained_to_300 = json.loads((run_dir / "checkpoints" / "model_300_steps.json").read_text())["wall_time_s"]
    assert 0 < trained_to_300 <= evaluation["wall_time_s"]
    (run_dir / "evaluation.json").unlink()  # as if the run had been interrupted after its last checkpoint
    script("train.py", *common, "--steps", "400", "--resume")
    resumed = json.loads((run_dir / "evaluation.json").read_text())
    assert resumed["resumed_from"] == 300 and resumed["wall_time_s"] > trained_to_300  # counts the time before
    script("train.py", *common, "--steps", "400", "--resume")  # nothing left to learn: only re-evaluates
    again = json.loads((run_dir / "evaluation.json").read_text())
    assert again["resumed_from"] == 400 and again["wall_time_s"] >= resumed["wall_time_s"]  # the time adds up
    history = json.loads((run_dir / "config.json").read_text())
    assert history["provenance"] == config["provenance"] and len(history["resumes"]) == 2
    assert all("--resume" in r["command"] for r in history["resumes"])
    out = script(
        "evaluate.py",
        "option",
        "--option",
        "Stop",
        "--model",
        str(run_dir / "model.zip"),
        "--episodes",
        "2",
        "--json",
        "--out",
        str(tmp_path / "evals"),
    )
    summary = last_json(out)
    assert (
        summary["episodes"] == 2
        and sum(summary[k] for k in ("success", "violation", "collision", "off_road", "timeout")) == 2
    )
    assert summary == direct_option_evaluation("Stop", str(run_dir / "model.zip"), 2)  # same seeds, same counts
    assert "Stop: 2/2 episodes [" in out.stderr
    assert len(list((tmp_path / "evals").glob("*.md"))) == 1


def test_option_evaluation_reports_progress_on_stderr_and_counts_as_the_library(tmp_path):
    from wisemove_sumo.backends import PROGRAMMED_POLICY

    args = ["option", "--option", "Stop", "--programmed", "--episodes", "3", "--json", "--out"]
    # a folder each: the report is named to the second, and two fast runs would share the name
    shown = script("evaluate.py", *args, str(tmp_path / "shown"))
    quiet = script("evaluate.py", *args, str(tmp_path / "quiet"), "--no-progress")
    expected = direct_option_evaluation("Stop", PROGRAMMED_POLICY, 3)
    assert last_json(shown) == last_json(quiet) == expected
    assert expected["success"] == 3 and expected["seed"] == 1_000_000  # the hand-written Stop rule stops
    assert "Stop: 3/3 episodes [success 3]" in shown.stderr and "episodes [" not in quiet.stderr
    assert "episodes [" not in shown.stdout


@pytest.mark.slow
def test_resume_refuses_a_folder_with_other_settings(tmp_path):
    run_dir = tmp_path / "run"
    script(
        "train.py",
        "low-level",
        "--option",
        "Wait",
        "--steps",
        "50",
        "--run-dir",
        str(run_dir),
        "--no-progress-bar",
        "--eval-episodes",
        "0",
    )
    out = script(
        "train.py",
        "low-level",
        "--option",
        "Stop",
        "--steps",
        "50",
        "--run-dir",
        str(run_dir),
        "--no-progress-bar",
        "--eval-episodes",
        "0",
        "--resume",
        check=False,
    )
    assert out.returncode == 2 and "holds a run with other settings" in out.stderr


@pytest.mark.parametrize(
    "name, args, message",
    [
        ("train.py", ["low-level", "--option", "Stp"], "invalid choice: 'Stp'"),
        ("train.py", ["low-level", "--option", "Stop", "--steps", "0"], "error: steps must be at least 1, got 0."),
        ("train.py", ["high-level", "--graph", "missing.json", "--steps", "5"], "does not exist"),
        ("train.py", ["low-level", "--option", "Stop", "--algo", "ppo"], "invalid choice: 'ppo'"),
        ("evaluate.py", ["option", "--option", "Stop", "--model", "missing.zip"], "does not exist"),
        ("evaluate.py", ["option", "--option", "Stop"], "one of the arguments --model --programmed is required"),
        ("bench.py", ["nothing"], "invalid choice: 'nothing'"),
        ("bench.py", ["mcts", "--decisions", "0"], "argument --decisions: takes a whole number >= 1, got '0'"),
        ("bench.py", ["world", "--vehicles", "24", "--steps", "many"], "argument --steps: takes a whole number >= 1"),
        ("reproduce.py", ["table2", "--trials", "0"], "must be a positive integer"),
        ("reproduce.py", ["table2", "--options", "Stp"], "invalid choice: 'Stp'"),
        ("reproduce.py", ["ceiling", "--scenarios", "paper"], "'paper' has no priority road"),
        ("reproduce.py", ["ceiling", "--episodes", "0"], "must be a positive integer"),
        ("evaluate.py", ["full", "--graph", "missing.json", "--episodes", "1"], "does not exist"),
        ("evaluate.py", ["full", "--episodes", "0"], "must be a positive integer"),
    ],
)
def test_bad_arguments_exit_2_with_a_clear_message(name, args, message):
    out = script(name, *args, check=False)
    assert out.returncode == 2 and message in out.stderr, out.stderr
    assert "Traceback" not in out.stderr and message in out.stderr.strip().splitlines()[-1], out.stderr


def test_the_package_command_is_the_scripts_command():
    module = subprocess.run([sys.executable, "-m", "wisemove_sumo", "bench", "nothing"], capture_output=True, text=True)
    assert module.returncode == 2 and "invalid choice: 'nothing'" in module.stderr
    listed = subprocess.run(
        [sys.executable, "-m", "wisemove_sumo", "--help"], capture_output=True, text=True, check=True
    )
    for command in ("train", "evaluate", "reproduce", "replay", "bench"):
        assert command in listed.stdout


@pytest.mark.slow
def test_high_level_training_and_full_evaluation(tmp_path):
    run_dir = tmp_path / "high"
    script(
        "train.py",
        "high-level",
        "--graph",
        str(ROOT / "configs" / "manual.json"),
        "--steps",
        "60",
        "--eval-episodes",
        "2",
        "--run-dir",
        str(run_dir),
        "--no-progress-bar",
        "--checkpoint-every",
        "30",
    )
    evaluation = json.loads((run_dir / "evaluation.json").read_text())
    assert evaluation["evaluation"]["episodes"] == 2 and (run_dir / "model.zip").is_file()
    out = script(
        "evaluate.py",
        "full",
        "--mode",
        "manual",
        "--graph",
        str(ROOT / "configs" / "manual.json"),
        "--episodes",
        "2",
        "--trials",
        "2",
        "--workers",
        "2",
        "--json",
        "--out",
        str(tmp_path / "evals"),
        "--record",
        str(tmp_path / "rec"),
    )
    summary = last_json(out)
    assert summary["mode"] == "manual" and summary["success"]["mean"] == 100.0
    assert len(list((tmp_path / "rec").glob("*.json"))) == 4
    report = next((tmp_path / "evals").glob("full-paper-manual-manual-*.json"))
    episodes = json.loads(report.read_text())["episodes_detail"]
    assert all(e["timeline"] and e["option"] for e in episodes)
    assert [e["seed"] for e in episodes] == [2_000_000, 2_000_001, 2_000_002, 2_000_003]  # trial order kept
    assert "full manual: 4/4 episodes [success 4]" in out.stderr  # both workers' episodes reached the bar


@pytest.mark.slow
def test_train_all_builds_the_hierarchy(tmp_path):
    out = tmp_path / "all"
    script(
        "train.py",
        "all",
        "--algo",
        "sac",
        "--low-level-steps",
        "60",
        "--high-level-steps",
        "20",
        "--eval-episodes",
        "1",
        "--out",
        str(out),
        "--no-progress-bar",
    )
    assert json.loads((out / "low-level" / "Stop" / "config.json").read_text())["run"]["algo"] == "sac"
    graph = json.loads((out / "graph.json").read_text())
    assert graph["mode"] == "rl" and Path(graph["high_level_policy"]).is_file()
    assert all(Path(node["policy"]).is_file() for node in graph["nodes"].values())


def test_the_readme_main_job_runs_on_the_shipped_hierarchy(tmp_path):
    out = script("evaluate.py", "full", "--episodes", "2", "--json", "--out", str(tmp_path))
    summary = last_json(out)
    assert (
        summary["mode"] == "rl"
        and sum(summary[k]["mean"] for k in ("success", "violation", "collision", "off_road", "timeout")) == 100.0
    )
    # Seeds 2000000 and 2000001 both succeed with the shipped models (as every one of the main job's 100 does).
    assert summary["success"] == {"mean": 100.0, "std": 0.0}
    assert all(summary[k]["mean"] == 0.0 for k in OUTCOMES[1:])
    assert "full rl: 2/2 episodes [success 2]" in out.stderr and "trial 1/1 done" in out.stderr
    assert out.stdout.startswith("full task, mode rl: success 2/2 (100.0%, 95% CI 34.2-100.0), violation 0/2 ")
    report = json.loads(next(tmp_path.glob("full-paper-default-rl-*.json")).read_text())
    assert [(e["seed"], e["outcome"]) for e in report["episodes_detail"]] == [
        (2_000_000, "success"),
        (2_000_001, "success"),
    ]


def test_inference_benchmark_reports_every_shipped_policy():
    figures = json.loads(script("bench.py", "inference", "--calls", "20", "--json").stdout)
    for name in ("KeepLane", "Stop", "Wait", "Follow", "ChangeLane", "high_level_q"):
        assert figures[f"{name}_numpy_us"] > 0 and figures[f"{name}_speedup_vs_forward"] > 0


def test_world_benchmark_times_a_generated_junctions_cut_out_against_its_bare_loop():
    out = script("bench.py", "world", "--cutout", "--episodes", "2", "--steps", "20", "--json")
    figures = json.loads(out.stdout)
    assert figures["junction_pieces"] > 1  # the generated all-way stop is not convex
    assert figures["npcs_placed"] >= 12 and 0 < figures["mean_npcs"] <= figures["npcs_placed"]
    assert figures["world_over_bare"] == figures["world_step_us"] / figures["bare_step_us"] > 0


def test_evaluations_run_in_a_named_scenario_and_report_intervals_and_metrics(tmp_path):
    out = script("evaluate.py", "full", "--scenario", "dense", "--episodes", "2", "--json", "--out", str(tmp_path))
    line = last_json(out)
    assert all(
        line["intervals"][k]["low"] <= line["intervals"][k]["rate"] <= line["intervals"][k]["high"] for k in OUTCOMES
    )
    report = json.loads(next(tmp_path.glob("full-dense-default-rl-*.json")).read_text())
    assert report["scenario"] == "dense" and report["intervals"]["success"]["episodes"] == 2
    assert report["metrics"]["episodes"] == 2 and "collisions" in report["metrics"]
    assert all({"min_ttc", "max_abs_jerk", "option_switches"} <= set(e["metrics"]) for e in report["episodes_detail"])
    assert "Wilson 95 %" in next(tmp_path.glob("full-dense-default-rl-*.md")).read_text()
    args = ["option", "--option", "Stop", "--programmed", "--episodes", "2", "--json", "--scenario", "dense"]
    option = last_json(script("evaluate.py", *args, "--out", str(tmp_path / "opt")))
    assert option["intervals"]["success"]["episodes"] == 2 and len(option["episodes_detail"]) == 2
    assert option["metrics"]["option_switches"]["max"] == 0


def test_the_main_job_json_line_carries_wilson_intervals(tmp_path):
    line = last_json(script("evaluate.py", "full", "--episodes", "2", "--json", "--out", str(tmp_path)))
    assert line["intervals"]["success"] == {
        "count": 2,
        "episodes": 2,
        "rate": 100.0,
        "low": line["intervals"]["success"]["low"],
        "high": 100.0,
    }
    assert 30.0 < line["intervals"]["success"]["low"] < 40.0  # Wilson 2 of 2: 34.2 %


def test_reproduce_ceiling_writes_its_table_and_says_where(tmp_path):
    out = script(
        "reproduce.py",
        "ceiling",
        "--scenarios",
        "two-way-stop",
        "--seeds",
        "0",
        "50",
        "--episodes",
        "2",
        "--results",
        str(tmp_path),
        "--no-progress",
    )
    assert "two-way-stop, seeds 0-1: ceiling 100.0 %" in out.stdout and "seeds 50-51" in out.stdout
    table = json.loads((tmp_path / "ceiling.json").read_text())
    assert [c["seeds"] for c in table["cells"]] == [[0, 1], [50, 51]]
    assert all(len(c["probes"]) == 2 for c in table["cells"])
    assert "reproduce.py ceiling" in (tmp_path / "ceiling.md").read_text()  # the command that made it
