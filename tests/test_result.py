"""A Result is complete when built and cannot be changed afterwards; a new one is made instead."""
import dataclasses
import pickle

import numpy as np
import pytest

from ancf_models import Pendulum, simulate
from messages import raises


@pytest.fixture(scope="module")
def result():
    return simulate(Pendulum(elements=2), "reference", t_end=0.02, velocities=True)


def test_a_result_cannot_be_changed(result):
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.times = result.times * 2
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.extra = 1
    for array in (result.times, result["angle"], *result.coordinates.values(), *result.velocities.values()):
        with raises(ValueError, "read-only"):                 # NumPy's read-only arrays
            array[0] = 1.0
    for table in (result.outputs, result.units, result.coordinates, result.velocities, result.info, result.run):
        with raises(TypeError, "Result"):
            table["new"] = 1
        with raises(TypeError, "Result"):
            table.update({"new": 1})
    with pytest.raises(AttributeError):
        result.run["outputs"].append("x")        # lists are kept as tuples


def test_a_new_result_where_something_is_added(result):
    recorded = result.with_run(command=["ancf-models", "run", "pendulum"])
    assert recorded.run["command"] == ("ancf-models", "run", "pendulum") and "command" not in result.run
    assert recorded.times is not result.times and np.array_equal(recorded.times, result.times)


def test_a_result_pickles_and_stays_unchangeable(result):
    copy = pickle.loads(pickle.dumps(result))
    assert np.array_equal(copy["angle"], result["angle"]) and copy.run["specification"] == Pendulum(elements=2)
    with raises(TypeError, "Result"):
        copy.info["new"] = 1
    with raises(ValueError, "read-only"):
        copy.times[0] = 1.0


def test_repr_is_one_short_line(result):
    """``print(result)`` tells what the run is, not every array it holds."""
    text = repr(result)
    assert text == str(result) and "\n" not in text and len(text) < 200
    assert text.startswith("<Result reference: time 0 .. 0.02 s, 21 samples; angle (rad), tip_deflection (m); ")
    assert "20 steps of 0.001 s" in text and "array" not in text and "[" not in text
