"""Engine profiles: every registered engine has one, the studies refuse an engine without one,
engines are taken by name or by class, and the package's profiles agree with their engines."""
import dataclasses

import numpy as np
import pytest

from ancf_models import Pendulum, simulate
from ancf_models.engines import (
    DEFAULT_ENGINE,
    ENGINES,
    REFERENCE_ENGINE,
    engine_class,
    engine_name,
    engine_profile,
    get_engine,
)
from ancf_models.engines.profile import EngineProfile, StressIntegrator, Target, step_family
from ancf_models.engines.reference_engine import ReferenceEngine
from ancf_models.errors import BadInput
from ancf_models.problems.cases import CASES
from ancf_models.studies import bench, stress, validate
from ancf_models.studies.stress.plan import element_options, integrators
from conftest import WITH_PLUGIN
from messages import raises


class Profileless(ReferenceEngine):
    """The reference engine without a profile: it runs, but no study takes it."""

    name = "profileless"
    profile = None


@pytest.mark.parametrize("name", WITH_PLUGIN)
def test_every_registered_engine_has_a_profile(name, plugin):
    """The package's engines and the test plugin's (registered through the entry-point group)."""
    profile = engine_profile(name)
    assert isinstance(profile, EngineProfile)
    assert profile.family(profile.reference_family).full and profile.stress and profile.line_style
    if name != REFERENCE_ENGINE:      # validated against the reference engine on every named case
        assert set(profile.tolerances) == {c.name for c in CASES}


def test_bench_families_are_unique_over_the_engines():
    names = [f.name for e in ENGINES for f in engine_profile(e).bench]
    assert len(names) == len(set(names))


@pytest.mark.parametrize("study", [
    lambda: bench.configurations(bench.QUICK, (Profileless,)),
    lambda: bench.reference_step(bench.QUICK, Profileless),
    lambda: bench.run_bench(bench.QUICK, ("pendulum",), (Profileless,)),
    lambda: integrators((Profileless,)),
    lambda: element_options(Profileless, 4),
    lambda: stress.run_studies(stress.QUICK, (Profileless,)),
    lambda: validate.engines((Profileless,)),
])
def test_an_engine_without_a_profile_is_refused(study):
    with raises(BadInput, "profileless", "Profileless.profile", "EngineProfile"):
        study()


def test_validation_needs_tolerances_for_every_case():
    class Untolerant(ReferenceEngine):
        name = "untolerant"
        profile = dataclasses.replace(engine_profile("reference"), tolerances={"pendulum": {}})

    with raises(BadInput, "untolerant", "tolerances", "slider-crank-eq46"):
        validate.engines((Untolerant,))


def test_a_profile_is_checked_when_made():
    family = step_family("f GA", (1e-3,), (1e-3,))
    with raises(BadInput, "reference_family", "g", "f GA"):
        EngineProfile(bench=(family,), reference_family="g", stress=(StressIntegrator("f"),), line_style="-")
    with raises(BadInput, "stress", "StressIntegrator"):
        EngineProfile(bench=(family,), reference_family="f GA", stress=(), line_style="-")
    with raises(BadInput, "bench", "BenchFamily"):
        EngineProfile(bench=(), reference_family="f GA", stress=(StressIntegrator("f"),), line_style="-")
    with raises(BadInput, "kind", "speed", "overhead", "baseline", "same_step", "scaling"):
        Target("speed", "x", 1.0)
    assert Target("baseline", "b", 1.5).passes(1.6) and not Target("scaling", "s", 1.0).passes(1.1)
    with raises(BadInput, "against", "same_step", "overhead"):
        Target("overhead", "x", 1.1, against="reference")


def test_engines_by_name_or_by_class():
    assert engine_class(DEFAULT_ENGINE) is type(get_engine(DEFAULT_ENGINE))
    assert engine_class(Profileless) is Profileless and engine_name(Profileless) == "profileless"
    with raises(BadInput, "engine", "fourth", *ENGINES):
        get_engine("fourth")
    with raises(BadInput, "engine", "dict", "Engine"):
        get_engine(dict)
    # a class runs as its name would: the same numbers, reported under its own name
    here, named = simulate(Pendulum(), Profileless, t_end=0.05), simulate(Pendulum(), "reference", t_end=0.05)
    assert here.engine == "profileless" and np.array_equal(here["angle"], named["angle"])


def test_the_exudyn_variants_are_not_its_defaults():
    from ancf_models.engines.exudyn_engine.options import engine_options

    defaults = engine_options({})
    variants = [f for f in engine_profile("exudyn").bench if f.variant]
    assert variants and all(engine_options(dict(f.options)) for f in variants)    # known options, valid values
    for family in variants:
        assert any(defaults[key] != value for key, value in family.options) or family.newton_tolerance, family.name


def test_mesh_options_cap_the_ffr_modes_on_coarse_meshes():
    # one element has two bending modes under a clamped frame
    assert element_options("ffr", 1) == {"modes": 2} and element_options("ffr", 10) == {"modes": 10}
    assert element_options("exudyn", 1) == {} == element_options("reference", 160)
