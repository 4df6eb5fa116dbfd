"""Ship a trained model: copy it into models/ and record its provenance in models/MANIFEST.json.

    python scripts/ship.py option runs/low-level/Stop/ddpg-seed0      # -> models/options/Stop.zip
    python scripts/ship.py high-level runs/high-level/dqn-seed0        # -> models/high_level.zip
    python scripts/ship.py --set suite option runs/all-suite-sac-seed0/low-level/Stop
                                                  # -> models/suite/options/Stop.zip (configs/suite.json)

The manifest entry holds the training command and commit, and any resumes (from the run's config.json), the
steps, wall time and evaluation (from its evaluation.json), and the file's SHA-256; for a run on a
labelled mix of worlds (a junction pool: `junction-suite:100000-100199`) the label, and for a
high-level run the graph file it trained over, as it was (it may live outside the checkout).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import shutil
import sys
from pathlib import Path

from wisemove_sumo.provenance import atomic_path, stamp, write_json

REPOSITORY = Path(__file__).resolve().parent.parent
"""The checkout whose models/ this script ships into."""

MODELS = REPOSITORY / "models"
MANIFEST_NAME = "MANIFEST.json"
"""The provenance file in a models folder (one for every model set)."""


def summary_of(evaluation: dict | None) -> dict | None:
    """The evaluation without its per-episode detail, which the run folder keeps."""
    return None if evaluation is None else {k: v for k, v in evaluation.items() if k != "episodes_detail"}


def ship(kind: str, run_dir: Path, model_set: str | None = None, models: Path = MODELS) -> dict:
    """Copies the run's model into `models` (under `model_set/` for a set other than the paper's
    default one) and records its provenance in `models`/MANIFEST.json, keyed by the file's path."""
    config_file, evaluation_file, model = run_dir / "config.json", run_dir / "evaluation.json", run_dir / "model.zip"
    for path in (config_file, evaluation_file, model):
        if not path.is_file():
            raise FileNotFoundError(f"{path} is missing: is {run_dir} a finished training run?")
    config, evaluation = json.loads(config_file.read_text()), json.loads(evaluation_file.read_text())
    folder = models / model_set if model_set else models
    name = f"options/{config['run']['option']}" if kind == "option" else "high_level"
    target = folder / f"{name}.zip"
    key = f"{model_set}/{name}" if model_set else name
    with atomic_path(target) as staged:
        shutil.copyfile(model, staged)
    entry = {
        "file": str(target.relative_to(models.parent)),
        "sha256": hashlib.sha256(target.read_bytes()).hexdigest(),
        "command": config["provenance"]["command"],
        "commit": config["provenance"]["commit"],
        "resumes": config.get("resumes", []),
        "versions": config["provenance"]["versions"],
        "run": config["run"],
        "hyperparameters": config["hyperparameters"],
        "steps": evaluation["steps"],
        "wall_time_s": evaluation["wall_time_s"],
        "evaluation": summary_of(evaluation.get("evaluation")),
        "shipped": stamp(),
    }
    label = (config.get("world") or {}).get("label")
    if label:
        entry["world"] = label
    graph_file = Path(config["run"].get("graph", ""))
    if kind == "high-level" and graph_file.is_file():
        entry["graph"] = json.loads(graph_file.read_text())
    manifest_file = models / MANIFEST_NAME
    manifest = json.loads(manifest_file.read_text()) if manifest_file.exists() else {}
    manifest[key] = entry
    write_json(manifest_file, dict(sorted(manifest.items())))
    return entry


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("kind", choices=("option", "high-level"))
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--set", dest="model_set", help="a second model set's folder under models/ (e.g. suite)")
    args = parser.parse_args(argv)
    try:
        entry = ship(args.kind, args.run_dir, args.model_set)
    except FileNotFoundError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"shipped {entry['file']} (evaluation: {entry['evaluation']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
