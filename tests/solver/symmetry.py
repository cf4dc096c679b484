"""The mirror ν → −ν, ω → −ω, ū → −ū of a scene (cell j ↔ N − 1 − j), shared by the mirror tests."""

import math

from regolith_ref import Initial


def mirrored(scene):
    """The scene spun the other way with its initial layer reflected about ν = 0."""
    init = scene.initial
    return scene.replace(omega=-scene.omega,
                         initial=init if init.kind == "uniform" else
                         Initial(kind="dune", nu0=2 * math.pi - init.nu0, amplitude=init.amplitude,
                                 width=init.width, base=init.base))
