"""Replays a recording in sumo-gui: poses re-injected every step, the ego red and labelled.

sumo-gui runs through traci, in its own process: sumo-gui through libsumo is experimental in SUMO
1.28. Each recorded step, every vehicle is put exactly where the recording has it with
`moveToXY(keepRoute=2)`, so SUMO never drives anyone; vehicles are added at their first appearance
and removed when they vanish. A label above the ego shows the recorded time, the option in
control ("SHIELD" after it on a step where the runtime shield replaced the controller's action),
key atoms and broken rules.

Interactive (no screenshots, no GIF, not headless), the GUI starts paused (press play, pause,
single-step as in any sumo-gui run) and stays open at the end. A capture (screenshots or a GIF)
plays at once and closes at the end by itself, on whatever display: on the user's `DISPLAY` when
one is set, else (or with `headless=True`) under a private Xvfb server. It writes one PNG per
selected step and/or an animated GIF of them.
"""

from __future__ import annotations

import contextlib
import io
import os
import select
import shutil
import subprocess
import tempfile
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import sumo
import traci
from PIL import Image
from sumolib.miscutils import getFreeSocketPort
from traci.connection import Connection

from wisemove_sumo.errors import ConfigError, ReplayError
from wisemove_sumo.provenance import atomic_path
from wisemove_sumo.recording.format import Recording, VehicleInfo, VehiclePose
from wisemove_sumo.world.session import QUIET_FLAGS, base_command
from wisemove_sumo.world.world import EGO_ID

VIEW = "View #0"
EGO_COLOUR = (255, 0, 0, 255)
LABEL_PARAM = "PARAM_TEXT"
"""sumo-gui draws this vehicle parameter as text by default ("Show vehicle text param")."""
ATOMS_PARAM = "wisemove.atoms"
"""The ego's parameter listing every true atom (sumo-gui: right-click the ego, Show Parameter)."""
KEY_ATOMS = (
    "in_stop_region",
    "has_stopped_in_stop_region",
    "highest_priority",
    "in_intersection",
    "veh_ahead_too_close",
    "in_goal_region",
    "collision",
    "out_of_road",
)
"""The atoms the label lists when true (all of them are in the sidecar and the vehicle parameters)."""
CONNECT_TIMEOUT = 30.0
"""Seconds to wait for sumo-gui to open its traci port (it takes about a second)."""
XVFB_TIMEOUT = 10.0
"""Seconds to wait for Xvfb to report its display number."""
WINDOW_MIN_WIDTH = 900
"""Narrower sumo-gui windows wrap their toolbars into more rows [px]."""
WINDOW_CHROME = (10, 260)
"""Window size minus view size, with margin [px] (measured: 10 x 186..244 at widths 1400..600)."""
GUI_SETTINGS = """<viewsettings>
    <scheme name="wisemove replay">
        <vehicles vehicleQuality="2" vehicleText_show="1" vehicleText_size="50" vehicleText_color="white"
                  vehicleText_bgColor="0,0,0,170" vehicleText_constantSize="1"/>
    </scheme>
</viewsettings>
"""
"""Vehicles as car shapes, and the ego's label (white on dark grey)."""

Pose = tuple[float, float, float]
"""(x, y, angle) as traci reports them: front bumper [m], SUMO degrees."""


@dataclass(frozen=True)
class ReplaySettings:
    """How to replay; the defaults open an interactive, paused sumo-gui."""

    delay_ms: float | None = None
    """sumo-gui's delay between steps [ms]; None plays in real time (dt) when interactive and without
    delay when capturing. Ignored headless (0)."""
    screenshots: Path | None = None
    """Directory for one PNG per selected step (`step_00012.png`)."""
    every: int = 1
    """Select every `every`-th step (and always the last) for screenshots and the GIF."""
    gif: Path | None = None
    """Animated GIF of the selected steps, each shown for `every * dt`."""
    headless: bool = False
    """Run under a private Xvfb server, unpaused, closing at the end."""
    start: bool = False
    """Interactive: start playing at once instead of paused (a capture always does)."""
    size: tuple[int, int] = (800, 800)
    """View and screenshot size [px]; the window is made larger to hold its menus and toolbars."""
    extent: float = 65.0
    """The view shows at least this far from the junction centre (node C, the origin) [m]; the
    default holds the ego's start (60 m before the stop line at most) and its goal (60 m past)."""

    def __post_init__(self) -> None:
        if self.every < 1:
            raise ConfigError(f"ReplaySettings.every must be >= 1, got {self.every}.")
        if self.delay_ms is not None and self.delay_ms < 0:
            raise ConfigError(f"ReplaySettings.delay_ms must be >= 0, got {self.delay_ms}.")
        if min(self.size) < 16:
            raise ConfigError(f"ReplaySettings.size must be at least 16x16 px, got {self.size}.")
        if self.extent <= 0:
            raise ConfigError(f"ReplaySettings.extent must be positive, got {self.extent}.")

    @property
    def captures(self) -> bool:
        """Screenshots or a GIF are wanted."""
        return self.screenshots is not None or self.gif is not None

    @property
    def interactive(self) -> bool:
        """A person drives the GUI: it may open paused and stays open at the end.

        A capture or a headless run is not interactive: nobody may be there to press play or
        close the window, so it plays at once and quits at the end, whatever the display.
        """
        return not (self.headless or self.captures)

    def selected(self, step: int, steps: int) -> bool:
        """Whether `step` of `steps` gets a screenshot / GIF frame."""
        return step % self.every == 0 or step == steps - 1

    @property
    def window(self) -> tuple[int, int]:
        """The sumo-gui window size whose view is at least `size`."""
        return max(self.size[0] + WINDOW_CHROME[0], WINDOW_MIN_WIDTH), self.size[1] + WINDOW_CHROME[1]


@dataclass(frozen=True)
class ReplayResult:
    """What a replay did. `poses[k]` is what traci reported after step k was injected."""

    steps: int
    """Steps replayed (fewer than the recording's if the sumo-gui window was closed)."""
    poses: tuple[Mapping[str, Pose], ...]
    screenshots: tuple[Path, ...]
    """The PNGs kept in `settings.screenshots` (empty when they only fed the GIF)."""
    gif: Path | None


# -- display -----------------------------------------------------------------------------------
def _read_display(fd: int, proc: subprocess.Popen) -> str:
    """The display number Xvfb writes to `-displayfd` once it accepts clients."""
    deadline = time.monotonic() + XVFB_TIMEOUT
    data = b""
    while not data.endswith(b"\n"):
        ready, _, _ = select.select([fd], [], [], max(0.0, deadline - time.monotonic()))
        chunk = os.read(fd, 16) if ready else b""
        if not chunk:
            code = proc.poll()
            state = f"exited with code {code}" if code is not None else f"gave no display in {XVFB_TIMEOUT} s"
            raise ReplayError(f"Xvfb {state}; check that `Xvfb -displayfd 1` works on this machine.")
        data += chunk
    return ":" + data.decode().strip()


@contextlib.contextmanager
def virtual_display(window: tuple[int, int]) -> Iterator[str]:
    """Runs a private Xvfb server on a free display number (`-displayfd`) and yields its DISPLAY.

    Args:
        window: the largest window it must hold [px].

    Raises:
        ReplayError: Xvfb is not installed or does not start.
    """
    binary = shutil.which("Xvfb")
    if binary is None:
        raise ReplayError(
            "Xvfb is not installed, and a headless replay needs it: install it with "
            "`apt-get install -y xvfb`, or replay interactively on an X display."
        )
    width, height = max(1280, window[0] + 100), max(1024, window[1] + 100)
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(
        [binary, "-displayfd", str(write_fd), "-screen", "0", f"{width}x{height}x24", "-nolisten", "tcp"],
        pass_fds=(write_fd,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write_fd)
    try:
        yield _read_display(read_fd, proc)
    finally:
        os.close(read_fd)
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@contextlib.contextmanager
def _display(settings: ReplaySettings) -> Iterator[tuple[str, bool]]:
    """Yields (DISPLAY, headless): a private Xvfb when asked or needed, else the user's display."""
    display = os.environ.get("DISPLAY")
    if settings.headless or (settings.captures and not display):
        with virtual_display(settings.window) as private:
            yield private, True
    elif not display:
        raise ReplayError(
            "No X display (DISPLAY is unset) for an interactive replay: run it on a desktop, "
            "or replay headless (--headless, headless=True) with screenshots or a GIF."
        )
    else:
        yield display, False


# -- sumo-gui ------------------------------------------------------------------------------------
def _delay(recording: Recording, settings: ReplaySettings, headless: bool) -> float:
    """sumo-gui's `--delay` [ms]: 0 headless, else the one asked for, else real time (interactive) or 0."""
    if headless:
        return 0.0
    if settings.delay_ms is not None:
        return settings.delay_ms
    return recording.config.dt * 1000 if settings.interactive else 0.0


def _command(
    recording: Recording, settings: ReplaySettings, headless: bool, gui_settings: Path, port: int
) -> list[str]:
    """The sumo-gui command line; only an interactive replay may open paused and stay open at the end.

    With traci connected, a paused sumo-gui answers no `simulationStep` until someone presses
    play, and one without `--quit-on-end` stays open (so `close(wait=True)` waits) until someone
    closes its window: a capture on a real or `xvfb-run` display would wait forever.
    """
    net, routes = recording.network_files()
    command = [
        *base_command("sumo-gui", net, routes, recording.config.dt),
        "--gui-settings-file",
        str(gui_settings),
        "--window-size",
        f"{settings.window[0]},{settings.window[1]}",
        "--delay",
        repr(_delay(recording, settings, headless)),
        # Poses come from the recording: SUMO must not react to overlaps or stuck vehicles.
        "--collision.action",
        "none",
        "--time-to-teleport",
        "-1",
        *QUIET_FLAGS,
        "--remote-port",
        str(port),
    ]
    if not settings.interactive or settings.start:
        command += ["--start", "true"]
    if not settings.interactive:
        command += ["--quit-on-end", "true"]
    return command


def _connect(command: list[str], port: int, display: str, log: Path) -> Connection:
    """Starts sumo-gui and opens its traci connection (unpooled, so nothing global changes)."""
    env = dict(os.environ, DISPLAY=display, SUMO_HOME=sumo.SUMO_HOME)
    with log.open("w") as out:
        proc = subprocess.Popen(command, env=env, stdout=out, stderr=subprocess.STDOUT)
    wait = 0.1
    try:
        with contextlib.redirect_stdout(io.StringIO()):  # traci prints every retry
            return traci.connect(port, int(CONNECT_TIMEOUT / wait), proc=proc, waitBetweenRetries=wait)
    except (traci.TraCIException, traci.FatalTraCIError) as err:
        proc.kill()
        proc.wait()
        tail = log.read_text(errors="replace")[-2000:].strip() or "(no output)"
        raise ReplayError(f"sumo-gui did not start ({err}); its output:\n{tail}") from None


def _label(recording: Recording, step: int) -> str:
    trace = recording.trace[step]
    atoms = ", ".join(a for a in KEY_ATOMS if a in trace.atoms) or "-"
    broken = [n for n, v in zip(recording.rule_names, trace.verdicts, strict=False) if v == "false"]
    shield = "  SHIELD" if trace.shielded else ""
    lines = [f"t={trace.time:.1f} s  {recording.option_at(step) or '-'}{shield}", atoms]
    if broken:
        lines.append("broken: " + ", ".join(broken))
    return "\n".join(lines)


def _add(conn: Connection, vid: str, info: VehicleInfo) -> None:
    vehicle = conn.vehicle
    vehicle.add(vid, info.route, info.type, depart="now")
    vehicle.setSpeedMode(vid, 0)
    vehicle.setLaneChangeMode(vid, 0)
    vehicle.setLength(vid, info.length)
    vehicle.setWidth(vid, info.width)
    if vid == EGO_ID:
        vehicle.setColor(vid, EGO_COLOUR)


def _place(conn: Connection, pose: VehiclePose) -> None:
    """Puts the vehicle exactly at the pose; the recorded lane resolves overlapping (junction) lanes."""
    edge, _, index = pose.lane.rpartition("_")
    if not index.isdigit():  # no lane recorded (off the network): let SUMO map the position
        edge, index = "", "-1"
    conn.vehicle.moveToXY(pose.vid, edge, int(index), pose.x, pose.y, pose.angle, 2)


def _drive(
    conn: Connection, recording: Recording, settings: ReplaySettings, frames_dir: Path | None
) -> tuple[list[dict[str, Pose]], list[Path]]:
    """Injects every recorded step; returns the poses read back and the screenshots requested."""
    poses: list[dict[str, Pose]] = []
    shots: list[Path] = []
    vehicle = conn.vehicle
    for k, frame in enumerate(recording.frames):
        try:
            live = set(vehicle.getIDList())
            ids = [p.vid for p in frame]
            for vid in live.difference(ids):
                vehicle.remove(vid)
            for pose in frame:
                if pose.vid not in live:
                    _add(conn, pose.vid, recording.vehicles[pose.vid])
                _place(conn, pose)
            vehicle.setParameter(EGO_ID, LABEL_PARAM, _label(recording, k))
            vehicle.setParameter(EGO_ID, ATOMS_PARAM, " ".join(sorted(recording.trace[k].atoms)))
            if frames_dir is not None and settings.selected(k, recording.steps):
                shot = frames_dir / f"step_{k:05d}.png"
                # At the view's own size (any other renders a wrong part of the map), fitted to
                # `size` afterwards; written at the end of the next step.
                conn.gui.screenshot(VIEW, str(shot))
                shots.append(shot)
            conn.simulationStep()
            poses.append({vid: (*vehicle.getPosition(vid), vehicle.getAngle(vid)) for vid in ids})
        except traci.FatalTraCIError as err:
            if not settings.interactive:
                raise ReplayError(f"sumo-gui quit at step {k} of {recording.steps}: {err}") from None
            break  # the user closed the window
        except traci.TraCIException as err:
            raise ReplayError(f"sumo-gui refused step {k} of {str(recording.sidecar)!r}: {err}") from None
    return poses, shots


def _fit_to_size(paths: Sequence[Path], size: tuple[int, int]) -> None:
    """Cuts each screenshot to the aspect of `size` around its centre (the junction), then scales it to `size`.

    The view is a little larger than `size` (its height depends on how the toolbars wrap) and
    holds the square of `extent` in its shorter side, so the part kept still holds that square.
    """
    width, height = size
    for path in paths:
        with Image.open(path) as image:
            image.load()
        keep_w = min(image.width, round(image.height * width / height))
        keep_h = min(image.height, round(image.width * height / width))
        left, top = (image.width - keep_w) // 2, (image.height - keep_h) // 2
        image = image.crop((left, top, left + keep_w, top + keep_h))
        if image.size != size:
            image = image.resize(size, Image.Resampling.LANCZOS)
        image.save(path)


def _images(paths: Sequence[Path]) -> Iterator[Image.Image]:
    """The PNGs one at a time, each file closed once the next is asked for."""
    for path in paths:
        with Image.open(path) as image:
            yield image


def write_gif(frames: Sequence[Path], path: Path, duration_ms: float) -> Path:
    """Writes the PNG frames as a looping animated GIF, atomically; each frame shown `duration_ms`.

    Pillow merges a frame identical to the previous one into it; replay frames never are, as the
    ego's label shows the recorded time.
    """
    if not frames:
        raise ReplayError(f"No frames for the GIF {str(path)!r}.")
    first, *rest = frames
    with atomic_path(path) as staged, Image.open(first) as head:
        head.save(staged, format="GIF", save_all=True, append_images=_images(rest), duration=round(duration_ms), loop=0)
    return path


def replay(recording: Recording, settings: ReplaySettings = ReplaySettings()) -> ReplayResult:
    """Replays the recording in sumo-gui (see the module docstring); returns when sumo-gui has closed.

    Raises:
        ReplayError: no display and nothing to capture, Xvfb missing, or sumo-gui failing.
    """
    with _display(settings) as (display, headless), tempfile.TemporaryDirectory(prefix="wisemove-replay-") as scratch:
        scratch_dir = Path(scratch)
        gui_settings = scratch_dir / "gui-settings.xml"
        gui_settings.write_text(GUI_SETTINGS)
        frames_dir = settings.screenshots or (scratch_dir if settings.gif else None)
        if frames_dir is not None:
            frames_dir.mkdir(parents=True, exist_ok=True)
        port = getFreeSocketPort()
        conn = _connect(
            _command(recording, settings, headless, gui_settings, port), port, display, scratch_dir / "sumo-gui.log"
        )
        try:
            conn.gui.setBoundary(VIEW, -settings.extent, -settings.extent, settings.extent, settings.extent)
            poses, shots = _drive(conn, recording, settings, frames_dir)
        finally:
            with contextlib.suppress(traci.FatalTraCIError, traci.TraCIException, OSError):
                conn.close(wait=True)  # sumo-gui exits after writing the last screenshot
        missing = [s for s in shots if not s.is_file()]
        if missing:
            raise ReplayError(
                f"sumo-gui did not write {len(missing)} screenshot(s), e.g. {str(missing[0])!r}; "
                f"check that the directory is writable."
            )
        _fit_to_size(shots, settings.size)
        gif = None
        if settings.gif is not None and shots:
            gif = write_gif(shots, settings.gif, recording.config.dt * 1000 * settings.every)
        kept = tuple(shots) if settings.screenshots is not None else ()
        return ReplayResult(len(poses), tuple(poses), kept, gif)


__all__ = ["ReplayError", "ReplayResult", "ReplaySettings", "replay", "virtual_display", "write_gif"]
