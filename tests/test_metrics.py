"""The metrics every study and test measures with: energies, orders of convergence."""
import math

import numpy as np
import pytest

from ancf_models import Pendulum, simulate
from ancf_models.accuracy import metrics
from ancf_models.errors import BadInput
from messages import raises


class _Run(dict):
    """A stand-in Result: ``r[name]``."""


def test_gravity_energy_of_a_hanging_beam():
    spec = Pendulum(initial_angle=-math.pi / 2)
    mech = spec.mechanism()
    q = {ref: mech.reference(ref)[None, :] for ref in mech.all_nodes()}
    mass = spec.density * spec.area * spec.length
    assert metrics.gravity_energy(mech, q)[0] == pytest.approx(-mass * spec.gravity * spec.length / 2, rel=1e-13)


def test_energies_need_velocities():
    with raises(BadInput, "velocities"):
        metrics.energies(Pendulum().mechanism(), simulate(Pendulum(), t_end=0.01))


def test_successive_and_observed_orders_recover_the_order():
    t = np.linspace(0.0, 1.0, 11)
    runs = [_Run(y=np.sin(t) + 3.0 * h**2 * t) for h in (4e-3, 2e-3, 1e-3, 5e-4)]
    assert metrics.successive_orders(runs, "y") == pytest.approx([2.0, 2.0])
    third = [_Run(y=h**3 * t) for h in (0.3, 0.1, 1 / 30)]
    assert metrics.successive_orders(third, "y", ratio=3) == pytest.approx([3.0])
    assert metrics.observed_order(1e-3, 4e-6, 5e-4, 1e-6) == pytest.approx(2.0)
    assert metrics.observed_order(1e-3, 0.0, 5e-4, 1e-6) is None
