"""An independent NumPy/SciPy solver for planar mechanisms of ANCF beams.

The element of sections 2-3 of the paper (:mod:`.element`), the joints of
section 4 eliminated once (:mod:`.constraints`), the reduced equations
(:mod:`.assembly`), time integration (:mod:`.integrators`) and static
equilibrium (:mod:`.static`).  It does not use Exudyn.
"""
