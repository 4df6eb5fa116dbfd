"""The errors module: every library error is a WiseMoveError, and the did-you-mean hint."""

from __future__ import annotations

import inspect

import wisemove_sumo.errors as errors
from wisemove_sumo.errors import WiseMoveError, did_you_mean


def test_did_you_mean_names_the_closest_choice_or_nothing():
    assert did_you_mean("Stp", ["KeepLane", "Stop", "Wait"]) == " Did you mean 'Stop'?"
    assert did_you_mean("zzz", ["KeepLane", "Stop"]) == ""


def test_every_error_class_is_a_wisemove_error_with_a_docstring():
    classes = [c for _, c in inspect.getmembers(errors, inspect.isclass) if issubclass(c, BaseException)]
    assert len(classes) > 10
    for cls in classes:
        assert issubclass(cls, WiseMoveError), cls
        assert cls.__doc__ and cls.__doc__.startswith(("Raised", "Base")), cls
