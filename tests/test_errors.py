"""fullcar.errors, the one validation layer: the exact text of a refusal (the field, the value as
the user wrote it, the unit, the allowed range with open and closed ends) and the helpers'
boundaries. Several of these came from the mutation run (docs/reliability.md, "Mutation
testing"): each asserts a piece of the message or a boundary that no other test pinned."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fullcar.errors import Bound
from fullcar.errors import InputError
from fullcar.errors import InputTypeError
from fullcar.errors import UnknownNameError
from fullcar.errors import choice
from fullcar.errors import text_arg
from fullcar.errors import validated


@pytest.mark.parametrize(("bound", "text"), [
    (Bound(0, 3600, "s", lo_open=True), "(0, 3600] s"),
    (Bound(0, 3600, "s", hi_open=True), "[0, 3600) s"),
    (Bound(-1, 2.5), "[-1, 2.5]"),
    (Bound(0, math.inf, "N"), "[0, inf) N"),
    (Bound(-math.inf, 0, "m"), "(-inf, 0] m"),
])
def test_range_text_marks_open_and_closed_ends(bound, text):
    assert bound.text() == text


def test_a_refusal_names_where_the_field_the_value_the_unit_and_the_range():
    b = Bound(0, 10, "m/s", lo_open=True)
    with pytest.raises(InputError) as e:
        b.check("speed", np.float64(12.5), "simulate()")
    assert str(e.value) == ("simulate(): speed = 12.5 m/s is out of range; allowed (0, 10] "
                            "m/s")  # a NumPy number shown as the number, not np.float64(...)
    with pytest.raises(InputError) as e:
        b.check("speed", np.int64(0))
    assert str(e.value) == "speed = 0 m/s is out of range; allowed (0, 10] m/s"
    with pytest.raises(InputTypeError) as e:
        b.check("speed", "fast", "run")
    assert str(e.value) == ("run: speed must be a number in m/s, got str 'fast'; allowed "
                            "(0, 10] m/s")
    assert b.check("speed", 10) == 10.0 and b.check("speed", 1e-9) == 1e-9
    with pytest.raises(InputError, match="speed = inf"):
        b.check("speed", math.inf)


def test_unknown_choices_and_names():
    with pytest.raises(InputError) as e:
        choice("direction", "up", ("ccw", "cw"), "swd_profile()")
    assert str(e.value) == "swd_profile(): unknown direction 'up'; valid: ccw, cw"
    assert choice("direction", "cw", ("ccw", "cw")) == "cw"
    with pytest.raises(InputError, match="unknown model"):
        choice("model", ["14dof"], {"14dof": 1})  # unhashable: refused, not a TypeError
    assert str(UnknownNameError("no signal 'yaw'")) == "no signal 'yaw'"  # not KeyError's repr
    assert str(UnknownNameError()) == ""


def test_text_arguments():
    assert text_arg("name", "sedan") == "sedan"
    with pytest.raises(InputTypeError) as e:
        text_arg("name", 3, "vehicle()")
    assert str(e.value) == "vehicle(): name must be a string, got int 3"
    with pytest.raises(InputError) as e:
        text_arg("name", "  ", "vehicle()")
    assert str(e.value) == "vehicle(): name must not be empty"
    assert text_arg("name", "", empty=True) == ""


def test_validated_checks_named_arguments_before_the_body():
    calls = []

    @validated(rate=Bound(0, 5, "1/s", lo_open=True))
    def f(x, rate=1.0):
        calls.append(rate)
        return x * rate

    assert f(2, rate=3) == 6.0 and isinstance(calls[-1], float)
    with pytest.raises(InputError) as e:
        f(2, rate=0)
    assert str(e.value) == "f(): rate = 0 1/s is out of range; allowed (0, 5] 1/s"
    with pytest.raises(InputTypeError, match=r"^f\(\): "):
        f(2, 3, 4)
    assert len(calls) == 1 and f.bounds["rate"].hi == 5
