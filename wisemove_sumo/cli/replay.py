"""`wisemove-sumo replay RECORDING`: replay a recorded episode in sumo-gui.

RECORDING is the sidecar (`runs/ep3.json`), the FCD file or their common stem. Interactive, sumo-gui
opens paused: press play, pause or single-step as in any sumo-gui run; close the window to end.
Captures (--screenshots, --gif) play and close by themselves; with --headless, or a capture and no
DISPLAY, it runs under a private Xvfb server.
Exit status: 0 replayed, 2 bad recording or arguments, 1 replay failure (no display, no Xvfb...).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wisemove_sumo.cli.outputs import check_folder, check_new_files
from wisemove_sumo.errors import ConfigError, RecordingError, ReplayError


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--size must be WIDTHxHEIGHT in pixels, e.g. 800x800, got {text!r}") from None
    return width, height


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Adds `replay` to the CLI."""
    parser = commands.add_parser(
        "replay",
        help="replay a recorded episode in sumo-gui",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("recording", type=Path, help="sidecar .json, .fcd.xml or stem of a recording")
    parser.add_argument("--delay", type=float, metavar="MS", help="delay between steps [ms] (default: real time)")
    parser.add_argument("--screenshots", type=Path, metavar="DIR", help="write one PNG per selected step into DIR")
    parser.add_argument(
        "--every", type=int, default=1, metavar="K", help="select every K-th step and the last (default 1)"
    )
    parser.add_argument("--gif", type=Path, metavar="FILE", help="write an animated GIF of the selected steps")
    parser.add_argument("--force", action="store_true", help="overwrite an existing --gif FILE")
    parser.add_argument("--headless", action="store_true", help="run under a private Xvfb server and close at the end")
    parser.add_argument("--start", action="store_true", help="start playing at once instead of paused")
    parser.add_argument(
        "--size", type=_size, default=(800, 800), metavar="WxH", help="view and screenshot size (default 800x800)"
    )
    parser.add_argument(
        "--extent",
        type=float,
        default=65.0,
        metavar="M",
        help="show at least M metres around the junction (default 65: the ego's start to its goal)",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Loads the recording, replays it and says what was written."""
    from wisemove_sumo.recording import ReplaySettings, load_recording, replay

    check_folder(args.screenshots, "--screenshots")
    if args.gif is not None:
        check_folder(args.gif.parent, "--gif's folder")
        check_new_files([args.gif], args.force, "choose another --gif")
    try:
        recording = load_recording(args.recording)
        settings = ReplaySettings(
            delay_ms=args.delay,
            screenshots=args.screenshots,
            every=args.every,
            gif=args.gif,
            headless=args.headless,
            start=args.start,
            size=args.size,
            extent=args.extent,
        )
    except (RecordingError, ConfigError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    try:
        result = replay(recording, settings)
    except ReplayError as err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    outcome = recording.outcome
    detail = outcome.rule or outcome.vehicle
    print(
        f"Replayed {result.steps}/{recording.steps} steps of {recording.sidecar} "
        f"(outcome: {outcome.outcome.value}{f', {detail}' if detail else ''})."
    )
    if result.screenshots:
        print(f"{len(result.screenshots)} screenshots in {settings.screenshots}")
    if result.gif:
        print(f"GIF: {result.gif}")
    return 0
