"""A test engine from outside the package: the reference engine under another name.

It is what a third party writes to run ``validate``, ``bench`` and the contract suite on
its own engine: an :class:`~ancf_models.engines.base.Engine` subclass with a name and an
:class:`~ancf_models.engines.profile.EngineProfile`, registered through the entry-point
group ``ancf_models.engines`` (here by ``ancf_twin_engine-1.0.dist-info/entry_points.txt``
beside this module, found when this folder is on ``sys.path``).  Nothing of ``ancf_models``
is changed.  Its runs are those of the reference engine, bit for bit, so its validation
tolerances are zero.
"""
from ancf_models.engines.profile import EngineProfile, StressIntegrator, Target, Timing, step_family
from ancf_models.engines.reference_engine import ReferenceEngine
from ancf_models.model.specification import mechanism_of
from ancf_models.problems.cases import CASES, Tolerance

#: Bit-identical to the reference engine: no difference allowed.
EXACT = Tolerance()

PROFILE = EngineProfile(
    bench=(step_family("twin GA", (2e-3, 1e-3, 5e-4), (2e-3, 1e-3)),),
    reference_family="twin GA",
    timing=Timing(same_step_as="reference",
                  targets=(Target("same_step", "twin / reference at the same step", 1.5),)),
    stress=(StressIntegrator("twin generalized-alpha rho 0.9"),),
    tolerances={case.name: {o.name: EXACT for o in mechanism_of(case.spec).outputs} for case in CASES},
    line_style=":",
    notes=("twin is the reference engine under another name (a test of engines from outside the package)",))


class TwinEngine(ReferenceEngine):
    """The reference engine, registered as ``twin`` with a profile of its own."""

    name = "twin"
    profile = PROFILE
