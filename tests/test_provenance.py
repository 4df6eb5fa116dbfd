"""Atomic writes: a reader sees the old file or the whole new one; provenance names the commit."""

from __future__ import annotations

import pytest

from wisemove_sumo.provenance import atomic_path, git_commit, stamp, write_json


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "result.json"
    write_json(target, {"old": True})
    with pytest.raises(RuntimeError, match="disk full"), atomic_path(target) as tmp:
        tmp.write_text('{"half": ')
        raise RuntimeError("disk full")
    assert target.read_text() == '{\n  "old": true\n}\n'
    assert [p.name for p in tmp_path.iterdir()] == ["result.json"]


def test_the_temporary_keeps_the_suffix_and_lands_on_the_target(tmp_path):
    target = tmp_path / "sub" / "model.zip"
    with atomic_path(target) as tmp:
        assert tmp.suffix == ".zip" and tmp.parent == target.parent and not target.exists()
        tmp.write_bytes(b"zip")
    assert target.read_bytes() == b"zip" and len(list(target.parent.iterdir())) == 1


def test_the_stamp_names_the_checkout_commit():
    commit = git_commit()
    assert commit == "unknown" or len(commit.removesuffix("-dirty")) == 40
    assert set(stamp()) == {"command", "commit", "created", "versions"}


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["/x/site-packages/wisemove_sumo/__main__.py", "evaluate", "full"], "python -m wisemove_sumo evaluate full"),
        (["/venv/bin/wisemove-sumo", "train", "all"], "wisemove-sumo train all"),
        (["scripts/train.py", "low-level", "--option", "Stop"], "python scripts/train.py low-level --option Stop"),
        (
            ["scripts/evaluate.py", "full", "--graph", "my graph.json"],
            "python scripts/evaluate.py full --graph 'my graph.json'",
        ),
    ],
)
def test_the_command_reads_as_a_user_would_type_it(monkeypatch, argv, expected):
    from wisemove_sumo.provenance import command_line

    monkeypatch.setattr("sys.argv", argv)
    assert command_line() == expected


def test_an_installed_package_is_named_by_its_version_where_a_checkout_names_its_commit(monkeypatch, tmp_path):
    from importlib import metadata

    from wisemove_sumo import provenance

    in_checkout = stamp()
    assert provenance.made_by(in_checkout).endswith(f"at commit `{in_checkout['commit']}`")
    monkeypatch.setattr(provenance, "SOURCE_TREE", tmp_path)  # as in site-packages: no checkout of ours here
    installed = stamp()
    version = metadata.version("wisemove_sumo")
    assert installed["commit"] == "unknown" and installed["versions"]["wisemove_sumo"] == version
    assert provenance.made_by(installed) == f"`{installed['command']}` with wisemove_sumo {version} (installed package)"
