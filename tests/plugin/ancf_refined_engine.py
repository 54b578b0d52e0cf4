"""A second test engine from outside the package, with a discretisation setting of its own.

``refined`` runs the reference engine on every beam's elements cut into ``refinement`` equal parts
(its engine option: an integer >= 1, default :data:`DEFAULT_REFINEMENT`) and reports the nodes of the
mechanism it was given, which are nodes of the finer mesh.  Its discretisation is therefore not the
mechanism's elements alone but that option, and it says so through its profile: its ``refine`` hook
multiplies ``refinement`` (an error estimate, a benchmark point of a mesh family and ``accuracy=``
refine it there), and one of its benchmark families sets the option itself.  It is registered through
the entry-point group ``ancf_models.engines`` by ``ancf_refined_engine-1.0.dist-info/entry_points.txt``
beside this module: this module and that line are all it takes (docs/architecture.md, "Adding an
engine").  Its validation tolerances are about twice its measured differences from the reference
engine on the case's own mesh.
"""
import dataclasses

from ancf_models.engines.base import EngineRun
from ancf_models.engines.profile import (
    EngineProfile,
    StressIntegrator,
    Target,
    Timing,
    mesh_family,
    step_family,
)
from ancf_models.engines.reference_engine import ReferenceEngine
from ancf_models.model import checks
from ancf_models.model.refine import refined
from ancf_models.model.refs import NodeRef
from ancf_models.problems.cases import Tolerance

#: The engine's name and its option.
NAME, OPTION = "refined", "refinement"
#: Every beam's elements cut into this many parts unless the option says otherwise.
DEFAULT_REFINEMENT = 2


def refinement(options) -> tuple:
    """``(refinement, the other options)`` of the engine ``options`` (checked: ValueError naming it)."""
    rest = dict(options or {})
    return checks.integer_at_least(OPTION, rest.pop(OPTION, DEFAULT_REFINEMENT), 1), rest


def _finer(spec, options, factor: int = 2) -> tuple:
    """The profile's ``refine``: the same specification, its ``refinement`` times ``factor``."""
    r, _ = refinement(options)
    return spec, {**options, OPTION: r * factor}


def _fine_ref(ref, r: int):
    """Node ``ref`` of the given mesh as a node of the mesh refined ``r`` times (bodies unchanged)."""
    return NodeRef(ref.beam, ref.index * r) if isinstance(ref, NodeRef) else ref


#: Case -> output -> largest difference from the reference engine (output units): about twice those
#: measured at the validation step on the case's own mesh (its default refinement 2 against 1).
MEASURED = {
    "pendulum": {"angle": 5.3e-05, "tip_deflection": 0.00012},
    "slider-crank-eq46": {"crank_angle": 0.00015, "slider_x": 2.1e-05, "rod_midpoint_deflection": 1.8e-05},
    "slider-crank-eq45": {"crank_angle": 6.3e-05, "slider_x": 8e-06, "rod_midpoint_deflection": 1.1e-05},
    "spin-up-beam": {"hub_angle": 1e-12, "tip_deflection": 0.0036, "tip_axial_displacement": 0.00013},
    "pendulum-tip-mass": {"angle": 3.3e-05, "tip_deflection": 0.00017},
    "hub-beam": {"hub_angle": 0.00015, "hub_rate": 0.0012, "tip_deflection": 0.0023},
    "slider-crank-eq45-slider-mass": {"crank_angle": 4.6e-05, "slider_x": 3.8e-06, "rod_midpoint_deflection": 2.5e-05},
    # twice the measured 1.8e-2 rad, 1.9e-2 m and 2.1e-2 m: the paper's element converges slowly on this beam
    "flexible-pendulum": {"angle": 0.037, "tip_x": 0.037, "tip_y": 0.042},
    # twice the measured 3.6e-2 m and 3.3e-2 m: the paper's element does not converge to the circle
    "roll-up": {"tip_x_displacement": 0.072, "tip_y_displacement": 0.066},
}


PROFILE = EngineProfile(
    bench=(step_family("refined GA", (2e-3, 1e-3, 5e-4), (2e-3, 1e-3)),
           step_family("refined GA refinement=1", (2e-3, 1e-3), (2e-3,), {OPTION: 1}),
           mesh_family("refined GA finer", {2: (1e-3,)}, {2: (2e-3,)})),    # refinement 4, by _finer
    reference_family="refined GA",
    timing=Timing(same_step_as="reference",
                  targets=(Target("same_step", "refined / reference at the same step", 8.0),)),
    stress=(StressIntegrator("refined generalized-alpha rho 0.9"),),
    tolerances={name: {output: Tolerance(absolute=limit) for output, limit in outputs.items()}
                for name, outputs in MEASURED.items()},
    line_style="--",
    refine=_finer,
    notes=("refined is the reference engine on twice the elements by default (its option refinement; a test "
           "of an engine from outside the package with a discretisation of its own)",))


class RefinedEngine(ReferenceEngine):
    """The reference engine on every beam's elements times its option ``refinement``."""

    name = NAME
    #: The strain energy is that of the given mesh (the nodes it reports), exact at refinement 1 only.
    conservative_options = {OPTION: 1}
    profile = PROFILE

    def _refined(self, mechanism, settings, nodes):
        r, rest = refinement(settings.options)
        mapping = {ref: _fine_ref(ref, r) for ref in nodes}
        return refined(mechanism, r), dataclasses.replace(settings, options=rest), mapping, r

    @staticmethod
    def _back(run: EngineRun, mapping: dict, r: int) -> EngineRun:
        """``run`` of the refined mesh, reported for the nodes of the given one."""
        run.coordinates = {ref: run.coordinates[fine] for ref, fine in mapping.items()}
        if run.velocities is not None:
            run.velocities = {ref: run.velocities[fine] for ref, fine in mapping.items()}
        run.info = {**run.info, OPTION: r}
        return run

    def dynamic(self, mechanism, settings, nodes, velocities: bool = False) -> EngineRun:
        """The reference engine's run of the refined mesh, at the given mesh's nodes."""
        fine, settings, mapping, r = self._refined(mechanism, settings, nodes)
        return self._back(super().dynamic(fine, settings, list(dict.fromkeys(mapping.values())),
                                          velocities=velocities), mapping, r)

    def static(self, mechanism, settings, nodes) -> EngineRun:
        """The reference engine's equilibria of the refined mesh, at the given mesh's nodes."""
        fine, settings, mapping, r = self._refined(mechanism, settings, nodes)
        return self._back(super().static(fine, settings, list(dict.fromkeys(mapping.values()))), mapping, r)

    def strain_energy(self, mechanism, coordinates: dict, options=None):
        """The strain energy of the given mesh from its nodes (the refined mesh's nodes in between are not
        reported): exact at ``refinement`` 1, the energy checks' option."""
        refinement(options)
        return super().strain_energy(mechanism, coordinates)

    def frequencies(self, mechanism, count: int = 3, options=None):
        """The reference engine's frequencies of the refined mesh."""
        r, _ = refinement(options)
        return super().frequencies(refined(mechanism, r), count)
