"""Bad input is refused before any episode or training runs: exit status 2, one line on stderr, nothing written."""

from __future__ import annotations

import json
import socket
from datetime import datetime

import pytest

from wisemove_sumo.cli import evaluate, main

STOP = ["evaluate", "option", "--option", "Stop", "--programmed", "--episodes", "1", "--no-progress"]
FULL = ["evaluate", "full", "--episodes", "1", "--no-progress"]


def refused(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """The last stderr line of a command that must exit 2 without a traceback (and print nothing on stdout)."""
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and "Traceback" not in err, (code, out, err)
    return err.strip().splitlines()[-1]


def files_under(path) -> list[str]:
    return sorted(str(p.relative_to(path)) for p in path.rglob("*"))


@pytest.mark.parametrize(
    "argv, message",
    [
        ([*STOP, "--seed", "-1"], "argument --seed: must be a whole number >= 0, got -1"),
        ([*FULL, "--seed", "-1"], "argument --seed: must be a whole number >= 0, got -1"),
        (["train", "low-level", "--option", "Stop", "--seed", "-1"], "error: seed must be >= 0, got -1."),
        (
            ["train", "low-level", "--option", "Stop", "--validation-seed", "-2"],
            "validation_seed must be >= 0, got -2.",
        ),
        (["train", "high-level", "--eval-seed", "-1"], "error: eval_seed must be >= 0, got -1."),
        (["train", "all", "--seed", "-3"], "error: seed must be >= 0, got -3."),
        (["reproduce", "ceiling", "--seeds", "-5"], "argument --seeds: must be a whole number >= 0, got -5"),
        (["bench", "verifier", "--seed", "-1"], "argument --seed: takes a whole number >= 0, got '-1'"),
        ([*FULL, "--ray", "cluster"], "--ray takes auto, local or HOST:PORT (e.g. 10.0.0.5:6379), got 'cluster'."),
        (
            [*FULL, "--ray", "127.0.0.1:1", "--ray-timeout", "0"],
            "argument --ray-timeout: must be a number of seconds > 0",
        ),
    ],
)
def test_a_bad_number_is_refused_before_any_work(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a default output folder would appear here
    assert message in refused(argv, capsys)
    assert files_under(tmp_path) == []


def test_an_output_folder_that_is_a_file_is_refused_before_the_episodes(capsys, tmp_path):
    taken = tmp_path / "taken"
    taken.write_text("mine")
    assert (
        refused([*STOP, "--out", str(taken)], capsys)
        == f"error: --out {taken} is a file; give a folder (it is created when missing)."
    )
    assert refused([*FULL, "--out", str(tmp_path / "out"), "--record", str(taken)], capsys).startswith(
        f"error: --record {taken} is a file"
    )
    below = taken / "evaluations"
    assert (
        refused([*FULL, "--out", str(below)], capsys) == f"error: --out {below} cannot be created: {taken} is a file."
    )
    assert refused(["reproduce", "ceiling", "--results", str(taken)], capsys).startswith(
        f"error: --results {taken} is a file"
    )
    assert refused(["train", "low-level", "--option", "Stop", "--run-dir", str(taken)], capsys).startswith(
        f"error: --run-dir {taken} is a file"
    )
    assert files_under(tmp_path) == ["taken"] and taken.read_text() == "mine"


class FrozenClock(datetime):
    """The evaluation's start time, the same second for every run, so two runs name the same files."""

    @classmethod
    def now(cls, tz=None):  # type: ignore[override]
        return cls(2026, 1, 2, 3, 4, 5)


def test_an_earlier_result_is_kept_unless_force(capsys, tmp_path, monkeypatch):
    monkeypatch.setattr(evaluate, "datetime", FrozenClock)
    out = tmp_path / "evals"
    assert main([*STOP, "--out", str(out)]) == 0
    names = files_under(out)
    assert names == [
        "option-Stop-paper-programmed-20260102-030405.json",
        "option-Stop-paper-programmed-20260102-030405.md",
    ]
    first = (out / names[0]).read_text()
    capsys.readouterr()
    message = refused([*STOP, "--out", str(out), "--seed", "7"], capsys)
    assert message == f"error: {out / names[0]} exists; pass --force to overwrite it, or choose another --out."
    assert (out / names[0]).read_text() == first  # nothing ran, nothing was rewritten
    assert main([*STOP, "--out", str(out), "--seed", "7", "--force"]) == 0
    assert json.loads((out / names[0]).read_text())["evaluation"]["seed"] == 7 and files_under(out) == names


@pytest.mark.parametrize("command", [STOP, FULL], ids=["option", "full"])
def test_an_earlier_recording_of_the_same_episodes_is_kept_unless_force(command, capsys, tmp_path):
    record = tmp_path / "rec"
    assert main([*command, "--out", str(tmp_path / "a"), "--record", str(record)]) == 0
    recorded = {name: (record / name).read_bytes() for name in files_under(record)}
    assert any(name.endswith(".json") for name in recorded) and any(name.endswith(".fcd.xml") for name in recorded)
    capsys.readouterr()
    message = refused([*command, "--out", str(tmp_path / "b"), "--record", str(record)], capsys)
    assert message.startswith("error: ") and message.endswith(
        "exists; pass --force to overwrite it, or choose another --record."
    )
    assert not (tmp_path / "b").exists() or files_under(tmp_path / "b") == []  # nothing ran
    assert {name: (record / name).read_bytes() for name in files_under(record)} == recorded
    other_seed = main([*command, "--out", str(tmp_path / "c"), "--record", str(record), "--seed", "7"])
    assert other_seed == 0 and len(files_under(record)) == 2 * len(recorded)  # other episodes: no clash
    assert main([*command, "--out", str(tmp_path / "d"), "--record", str(record), "--force"]) == 0


def test_a_run_folder_holding_a_run_needs_resume_or_force(capsys, tmp_path):
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    (run_dir / "config.json").write_text("{}")
    message = refused(["train", "low-level", "--option", "Stop", "--steps", "5", "--run-dir", str(run_dir)], capsys)
    assert message == (
        f"error: {run_dir} holds a run already: --resume continues it, --force trains it again from scratch "
        "(overwriting its model), or choose another --run-dir."
    )
    assert files_under(tmp_path) == ["run", "run/config.json"] and (run_dir / "config.json").read_text() == "{}"


def test_a_replay_keeps_an_existing_gif_unless_force(capsys, tmp_path):
    gif = tmp_path / "episode.gif"
    gif.write_bytes(b"GIF89a")
    message = refused(["replay", str(tmp_path / "missing"), "--gif", str(gif)], capsys)
    assert message == f"error: {gif} exists; pass --force to overwrite it, or choose another --gif."
    assert "missing" in refused(["replay", str(tmp_path / "missing"), "--gif", str(gif), "--force"], capsys)


def closed_port() -> int:
    """A local TCP port nothing listens on (bound, then released)."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_a_ray_address_that_does_not_answer_is_refused_at_once(capsys, tmp_path):
    ray = pytest.importorskip("ray")
    assert not ray.is_initialized()  # else the command would use that cluster and never look at the address
    port = closed_port()
    out = tmp_path / "evals"
    message = refused([*FULL, "--ray", f"127.0.0.1:{port}", "--ray-timeout", "3", "--out", str(out)], capsys)
    assert message.startswith(f"error: no Ray cluster answers at --ray 127.0.0.1:{port} within 3 s (")
    assert f"ray start --head --port {port}" in message and not out.exists()
