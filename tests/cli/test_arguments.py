"""Options made from the run dataclasses: names, defaults, help from the field docstrings, checks."""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import pytest

from wisemove_sumo.cli.arguments import add_dataclass_arguments, from_arguments, positive_int
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.json_config import field_docs
from wisemove_sumo.training import LowLevelRun


@dataclass(frozen=True)
class Probe:
    """A run with one field of each kind the CLI supports."""

    name: str
    """Required: no default."""
    steps: int = 10
    """How many steps."""
    rate: float = 0.5
    verbose: bool = True
    """Print more."""


def parser_for(cls: type, **kwargs: object) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="probe", exit_on_error=False)
    add_dataclass_arguments(parser, cls, **kwargs)  # type: ignore[arg-type]
    return parser


def test_field_docstrings_become_the_help():
    assert field_docs(Probe) == {"name": "Required: no default.", "steps": "How many steps.", "verbose": "Print more."}
    text = parser_for(Probe).format_help()
    assert "How many steps. (default 10)" in text and "--verbose, --no-verbose" in text


def test_options_parse_into_the_dataclass_with_its_defaults():
    args = parser_for(Probe).parse_args(["--name", "x", "--steps", "3", "--no-verbose"])
    assert from_arguments(Probe, args) == Probe(name="x", steps=3, rate=0.5, verbose=False)
    assert from_arguments(Probe, parser_for(Probe).parse_args(["--name", "y"])) == Probe(name="y")


def test_a_field_without_default_is_required_and_types_are_checked():
    with pytest.raises(SystemExit):
        parser_for(Probe).parse_args([])
    with pytest.raises(argparse.ArgumentError, match="invalid int value: 'many'"):
        parser_for(Probe).parse_args(["--name", "x", "--steps", "many"])


def test_aliases_and_choices_reach_the_real_run_dataclass():
    parser = parser_for(LowLevelRun, choices={"option": ["Stop", "Wait"]}, aliases={"validation_every": ["--every"]})
    run = from_arguments(LowLevelRun, parser.parse_args(["--option", "Wait", "--every", "0", "--no-additional-ltl"]))
    assert (run.option, run.validation_every, run.additional_ltl, run.steps) == ("Wait", 0, False, 100_000)
    with pytest.raises(argparse.ArgumentError, match="invalid choice: 'Follow'"):
        parser.parse_args(["--option", "Follow"])


def test_the_dataclass_checks_values_the_parser_lets_through():
    parser = parser_for(LowLevelRun)
    with pytest.raises(ConfigError, match=r"^steps must be at least 1, got 0\.$"):
        from_arguments(LowLevelRun, parser.parse_args(["--option", "Stop", "--steps", "0"]))


@pytest.mark.parametrize("text", ["0", "-3", "two"])
def test_positive_int_refuses_what_is_not_a_positive_whole_number(text):
    with pytest.raises(argparse.ArgumentTypeError, match="must be a positive integer"):
        positive_int(text)
    assert positive_int("7") == 7
