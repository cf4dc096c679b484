"""The controller (regolith_ref/controller.py): when a scene is at rest."""

import numpy as np

from regolith_ref import Scene
from regolith_ref.kt import Tendencies
from regolith_ref.solver import runner


def _at_rest(drive_over_friction):
    """``Controller.at_rest`` on a resting layer (m = 0, no mass flux) whose middle cell is driven
    at ``drive_over_friction`` × its friction bound, every other cell undriven."""
    control = runner([Scene(mu_e=0.4, omega=0.34, delta_deg=10.0, cells=32, t_end=1.0)])
    q1 = control.state.q1
    friction = 0.01 * q1
    R = np.zeros_like(q1)
    R[0, 8] = drive_over_friction * friction[0, 8]
    zero = np.zeros_like(q1)
    tend = Tendencies(L1=zero, R=R, friction=friction, speed=np.ones((1, 1)), u=zero, psi=-np.ones_like(q1))
    return bool(control.at_rest(tend)[0])


def test_a_resting_layer_is_at_rest_exactly_while_friction_holds_every_cell():
    """(2.8): a resting cell stays at rest while its drive |R| does not exceed the friction bound f
    (equality included); a drive of 1.01 f sets it moving, so the run is not at rest."""
    assert _at_rest(0.0) and _at_rest(0.5) and _at_rest(1.0)
    assert not _at_rest(1.01) and not _at_rest(-1.01)
