"""The value types (subclasses of ``ancf_models.model.values.Value``) behave exactly as
``@dataclass(frozen=True)`` classes: compared against twins made by dataclasses itself."""
import copy
import dataclasses
import importlib
import pickle

import pytest

from ancf_models import AxialDisplacement, NodeRef, Pendulum, PinToGround, SliderCrank, TransverseDeflection
from ancf_models.errors import BadInput
from ancf_models.model.values import Value
from ancf_models.problems.paper import paper_crank
from messages import raises

# every module that defines value types, so that Value.__subclasses__ sees them all
for _module in ("ancf_models", "ancf_models.problems.cases", "ancf_models.model.mechanism_files", "ancf_models.studies.sweeps",
                "ancf_models.studies.validate", "ancf_models.studies.stress", "ancf_models.studies.bench.measure"):
    importlib.import_module(_module)


def _all_value_types():
    found, stack = [], list(Value.__subclasses__())
    while stack:
        cls = stack.pop()
        found.append(cls)
        stack.extend(cls.__subclasses__())
    return sorted(set(found), key=lambda c: (c.__module__, c.__qualname__))


VALUE_TYPES = _all_value_types()


def _twin(cls):
    """A ``@dataclass(frozen=True)`` class with ``cls``'s name and fields, made by dataclasses."""
    specs = [(f.name, f.type, dataclasses.field(default=f.default, default_factory=f.default_factory,
                                                compare=f.compare, repr=f.repr, hash=f.hash))
             for f in dataclasses.fields(cls)]
    twin = dataclasses.make_dataclass(cls.__name__, specs, frozen=True)
    twin.__qualname__ = cls.__qualname__
    return twin


def _copy_of(value, twin):
    return twin(**{f.name: getattr(value, f.name) for f in dataclasses.fields(value)})


def _defaults_or_none(cls):
    try:
        return cls()
    except TypeError:   # has fields without defaults
        return None


def test_the_model_types_are_value_types():
    assert len(VALUE_TYPES) >= 30
    names = {c.__name__ for c in VALUE_TYPES}
    assert {"Beam", "Mechanism", "Pendulum", "SliderCrank", "RunSettings", "NodeRef", "Constant", "Case"} <= names
    assert all(dataclasses.is_dataclass(c) for c in VALUE_TYPES)


@pytest.mark.parametrize("cls", [c for c in VALUE_TYPES if _defaults_or_none(c) is not None], ids=lambda c: c.__name__)
def test_repr_eq_hash_as_a_frozen_dataclass(cls):
    value = cls()
    twin = _twin(cls)
    mirror = _copy_of(value, twin)
    assert repr(value) == repr(mirror)
    assert value == cls() and not (value != cls())
    assert value != mirror   # another class, as between two dataclasses
    try:
        expected = hash(mirror)
    except TypeError as error:   # a dict-valued field: unhashable, as the dataclass is
        with raises(TypeError, str(error).split("'")[1]):       # the unhashable type named
            hash(value)
    else:
        assert hash(value) == expected


def test_equality_compares_fields_and_class():
    beam, other = paper_crank(), dataclasses.replace(paper_crank(), elements=5)
    assert beam == paper_crank() and other != beam and len({beam, paper_crank(), other}) == 2
    deflection = TransverseDeflection("tip", NodeRef("beam", 0), NodeRef("beam", 1))
    axial = AxialDisplacement("tip", NodeRef("beam", 0), NodeRef("beam", 1))
    assert dataclasses.astuple(deflection) == dataclasses.astuple(axial) and deflection != axial
    assert (beam == "Beam()") is False and beam.__eq__(3) is NotImplemented


def test_immutable_after_init():
    beam = paper_crank()
    with raises(dataclasses.FrozenInstanceError, "elements"):
        beam.elements = 3
    with raises(dataclasses.FrozenInstanceError, "extra"):
        beam.extra = 1
    with raises(dataclasses.FrozenInstanceError, "elements"):
        del beam.elements
    assert beam == paper_crank()


def test_replace_pickle_copy_as_for_dataclasses():
    spec = SliderCrank(moment="eq46")
    assert dataclasses.replace(spec, moment="eq45") == SliderCrank()
    with raises(BadInput, "elements", 0):   # replace runs the checks again
        dataclasses.replace(paper_crank(), elements=0)
    for value in (spec, Pendulum().mechanism(), PinToGround(NodeRef("beam", 0))):
        for other in (pickle.loads(pickle.dumps(value)), copy.deepcopy(value), copy.copy(value)):
            assert other == value and hash(other) == hash(value) and other is not value


def test_compare_repr_and_hash_options_of_fields():
    class Sample(Value):
        a: int
        b: int = dataclasses.field(default=0, compare=False)
        c: str = dataclasses.field(default="x", repr=False)
        d: int = dataclasses.field(default=0, hash=False)

    twin = _twin(Sample)
    for args in ((1, 2, "y", 3), (1, 5, "y", 4), (2, 2, "z", 3)):
        value, mirror = Sample(*args), twin(*args)
        assert repr(value) == repr(mirror) and hash(value) == hash(mirror)
    assert Sample(1, 2) == Sample(1, 3) and Sample(1, d=1) != Sample(1, d=2)
    assert (Sample(1, 2) == Sample(1, 3)) == (twin(1, 2) == twin(1, 3))
