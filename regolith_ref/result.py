"""A run's result: arrays plus a summary. Writing it is atomic; plotting lives in ``plots``."""

from dataclasses import dataclass, field
import json
import os
import pathlib
import tempfile

import numpy as np

SUMMARY_KEYS = ("mass_initial", "mass_final", "mass_shed", "shed_fraction", "t_final", "stopped",
                "moving_fraction", "steps", "H_max", "nu_H_max")


@dataclass(frozen=True)
class Result:
    """Snapshots (T, N) of h, ū₂ (= ``u``), H = √g h (2.20), q₁, q₂ at times ``t``, and the summary;
    for a binary mixture (§5) also the small-grain fraction Φ̄ (= ``phi``, None otherwise)."""

    scene: object
    nu: np.ndarray
    t: np.ndarray
    h: np.ndarray
    u: np.ndarray
    H: np.ndarray
    q1: np.ndarray
    q2: np.ndarray
    summary: dict
    shed: dict = field(default_factory=dict)
    phi: np.ndarray | None = None
    history: dict = field(default_factory=dict)  # history_t, history_moving_fraction after every step

    def arrays(self):
        """What ``result.npz`` holds."""
        return {"nu": self.nu, "t": self.t, "H": self.H, "h": self.h, "u": self.u, "q1": self.q1,
                "q2": self.q2, **self.shed, **({"phi": self.phi} if self.phi is not None else {}), **self.history}


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


# mkstemp makes 0600 files: outputs get the modes of any file the user writes (0644 by default).
UMASK = _umask()


def _atomic_write(path, write):
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.fchmod(fd, 0o666 & ~UMASK)
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        pathlib.Path(tmp).unlink(missing_ok=True)
        raise


def save(result, directory):
    """Write ``result.npz`` and ``summary.json`` into ``directory``, each atomically."""
    directory = pathlib.Path(directory)

    def npz(tmp):
        with open(tmp, "wb") as stream:
            np.savez(stream, **result.arrays())

    def summary(tmp):
        pathlib.Path(tmp).write_text(json.dumps(result.summary, indent=2, allow_nan=False) + "\n")

    _atomic_write(directory / "result.npz", npz)
    _atomic_write(directory / "summary.json", summary)

