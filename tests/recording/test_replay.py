"""Replay in real sumo-gui under Xvfb: poses read back exactly, screenshots show the red ego, GIF frames."""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.recording import ReplayError, ReplaySettings, load_recording, record_episode, replay, virtual_display
from wisemove_sumo.recording.replay import _command
from wisemove_sumo.world import World, WorldConfig
from wisemove_sumo.world.session import QUIET_FLAGS, base_command

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "replay.py"
OLD = Path(__file__).resolve().parent / "data" / "format-1" / "ep.json"
"""A recording written before the package move (see test_reader.py)."""
HANG_GUARD = 120.0
"""[s] A capture of the 61-step recording takes about 3 s; a paused sumo-gui never ends."""
EVERY = 7
SELECTED = [0, 7, 14, 21, 28, 35, 42, 49, 56, 60]
"""Every 7th of the 61 steps, and the last."""
SIZE = (400, 400)


def require_xvfb() -> None:
    """GUI tests must fail, not skip, without Xvfb: CI installs it."""
    if shutil.which("Xvfb") is None:
        pytest.fail("Xvfb is not installed; the gui tests need it: `apt-get install -y xvfb`.")


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """Seed 0: four NPCs that leave the network mid-episode, a 60-step timeout."""
    world = World(WorldConfig(timeout=6.0))
    try:
        sidecar = record_episode(world, lambda _obs: (1.0, 0.0), tmp_path_factory.mktemp("rec") / "ep", seed=0)
    finally:
        world.close()
    return load_recording(sidecar)


@pytest.fixture(scope="module")
def replayed(recording, tmp_path_factory):
    require_xvfb()
    out = tmp_path_factory.mktemp("replay")
    settings = ReplaySettings(headless=True, screenshots=out / "shots", every=EVERY, gif=out / "ep.gif", size=SIZE)
    return replay(recording, settings), out


def _red_pixels(path: Path) -> np.ndarray:
    """(row, col) of the pixels in the ego's colour."""
    image = np.asarray(Image.open(path).convert("RGB")).astype(int)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return np.argwhere((r > 200) & (g < 60) & (b < 60))


def _assert_poses_read_back(result, recording) -> None:
    for k, (frame, got) in enumerate(zip(recording.frames, result.poses, strict=True)):
        assert set(got) == {p.vid for p in frame}, f"step {k}"
        for p in frame:
            x, y, angle = got[p.vid]
            assert (x, y) == pytest.approx((p.x, p.y), abs=1e-6), f"step {k}, {p.vid}"
            assert (angle - p.angle + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=1e-6), f"step {k}, {p.vid}"


@pytest.mark.gui
def test_replayed_poses_read_back_from_traci_equal_the_recorded_ones(replayed, recording):
    result, _ = replayed
    assert result.steps == recording.steps == 61
    _assert_poses_read_back(result, recording)


@pytest.mark.gui
def test_a_recording_from_before_the_package_move_replays_exactly(tmp_path):
    require_xvfb()
    old = load_recording(OLD)
    result = replay(old, ReplaySettings(headless=True, screenshots=tmp_path, every=60, size=SIZE))
    assert result.steps == old.steps == 61
    _assert_poses_read_back(result, old)
    assert [p.name for p in result.screenshots] == ["step_00000.png", "step_00060.png"]


@pytest.mark.gui
def test_a_capture_on_a_set_display_plays_and_closes_by_itself(recording, tmp_path, monkeypatch):
    """Issue 14: with DISPLAY set (a desktop, `xvfb-run`), `--screenshots` opened sumo-gui paused, waiting forever."""
    require_xvfb()
    shots = tmp_path / "shots"
    command = [
        sys.executable,
        str(SCRIPT),
        str(recording.sidecar),
        "--screenshots",
        str(shots),
        "--every",
        "30",
        "--size",
        "200x200",
    ]
    with virtual_display((900, 700)) as display:
        monkeypatch.setenv("DISPLAY", display)
        proc = subprocess.Popen(
            command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True
        )
        try:
            stdout, stderr = proc.communicate(timeout=HANG_GUARD)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)  # the script and the sumo-gui it started
            proc.communicate()
            pytest.fail(f"the capture on DISPLAY={display} did not end in {HANG_GUARD} s (sumo-gui paused?)")
    assert (proc.returncode, stderr) == (0, "")
    assert stdout == (f"Replayed 61/61 steps of {recording.sidecar} (outcome: timeout).\n3 screenshots in {shots}\n")
    assert sorted(p.name for p in shots.iterdir()) == ["step_00000.png", "step_00030.png", "step_00060.png"]


@pytest.mark.gui
def test_screenshots_are_the_selected_steps_and_show_the_red_ego_moving(replayed):
    result, out = replayed
    assert [p.name for p in result.screenshots] == [f"step_{k:05d}.png" for k in SELECTED]
    assert sorted(p.name for p in (out / "shots").iterdir()) == [p.name for p in result.screenshots]
    with Image.open(result.screenshots[0]) as image:
        assert (image.format, image.size) == ("PNG", SIZE)
    first, last = _red_pixels(result.screenshots[0]), _red_pixels(result.screenshots[-1])
    assert len(first) > 20 and len(last) > 20, "the ego's red must show in the screenshots"
    assert last[:, 1].mean() > first[:, 1].mean() + 5, "the ego drives east (+x): its red moves right"


@pytest.mark.gui
def test_gif_has_one_frame_per_selected_step(replayed, recording):
    result, out = replayed
    assert result.gif == out / "ep.gif"
    with Image.open(result.gif) as gif:
        assert (gif.format, gif.n_frames, gif.size) == ("GIF", len(SELECTED), SIZE)
        assert gif.info["duration"] == round(recording.config.dt * 1000 * EVERY)


@pytest.mark.gui
def test_cli_replays_headless_into_a_gif(recording, tmp_path):
    require_xvfb()
    gif = tmp_path / "cli.gif"
    done = subprocess.run(
        [
            sys.executable,
            str(SCRIPT),
            str(recording.sidecar),
            "--headless",
            "--gif",
            str(gif),
            "--every",
            "20",
            "--size",
            "200x200",
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert (done.returncode, done.stderr) == (0, "")
    assert done.stdout == f"Replayed 61/61 steps of {recording.sidecar} (outcome: timeout).\nGIF: {gif}\n"
    with Image.open(gif) as image:
        assert image.n_frames == 4  # steps 0, 20, 40, 60


def test_cli_reports_a_bad_recording_without_a_traceback(tmp_path):
    done = subprocess.run(
        [sys.executable, str(SCRIPT), str(tmp_path / "none.json"), "--headless"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.startswith(f"error: Recording sidecar {str(tmp_path / 'none.json')!r} does not exist;")


def test_interactive_replay_without_a_display_is_an_error(recording, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    message = (
        "No X display (DISPLAY is unset) for an interactive replay: run it on a desktop, "
        "or replay headless (--headless, headless=True) with screenshots or a GIF."
    )
    with pytest.raises(ReplayError, match=f"^{re.escape(message)}$"):
        replay(recording)


def test_missing_xvfb_names_the_install_command(monkeypatch, tmp_path):
    monkeypatch.setenv("PATH", str(tmp_path))
    with (
        pytest.raises(ReplayError, match=re.escape("install it with `apt-get install -y xvfb`")),
        virtual_display((900, 700)),
    ):
        pass


@pytest.mark.parametrize(
    ("settings", "interactive"),
    [
        (ReplaySettings(), True),
        (ReplaySettings(start=True, delay_ms=200.0), True),
        (ReplaySettings(screenshots=Path("shots")), False),
        (ReplaySettings(gif=Path("ep.gif"), delay_ms=50.0), False),
        (ReplaySettings(headless=True), False),
    ],
)
def test_only_an_interactive_replay_may_open_paused_and_stay_open(recording, settings, interactive):
    for headless in (False, True) if not settings.headless else (True,):
        command = _command(recording, settings, headless, Path("gui.xml"), 1234)
        net, routes = recording.network_files()
        assert command[:7] == base_command("sumo-gui", net, routes, recording.config.dt)
        assert " ".join(QUIET_FLAGS) in " ".join(command)
        flags = dict(zip(command[1::2], command[2::2], strict=True))
        assert settings.interactive is interactive
        assert ("--start" in flags) is (not interactive or settings.start)
        assert ("--quit-on-end" in flags) is (not interactive)
        delay = 0.0 if headless else settings.delay_ms if settings.delay_ms is not None else 100.0 * interactive
        assert float(flags["--delay"]) == pytest.approx(delay)


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"every": 0}, "ReplaySettings.every must be >= 1, got 0."),
        ({"delay_ms": -1.0}, "ReplaySettings.delay_ms must be >= 0, got -1.0."),
    ],
)
def test_bad_settings(settings, message):
    with pytest.raises(ConfigError, match=f"^{re.escape(message)}$"):
        ReplaySettings(**settings)
