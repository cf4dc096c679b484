"""Finding LAMMPS: its wheel needs libmpi.so.12, which the ``mpich`` wheel puts in the
environment's lib/ folder, where the dynamic loader does not look; it is loaded first, globally."""

import ctypes
import importlib
import os
import pathlib
import sys

EXTRA = 'the DE simulations need LAMMPS: pip install ".[dem]" (the lammps and mpich wheels)'


class DemUnavailable(RuntimeError):
    """LAMMPS (or the MPI library it links) cannot be loaded: the message names the extra."""


def _libmpi_candidates():
    for prefix in dict.fromkeys((sys.prefix, sys.base_prefix, os.environ.get("VIRTUAL_ENV", ""))):
        if prefix:
            yield pathlib.Path(prefix) / "lib" / "libmpi.so.12"


def lammps_module():
    """The ``lammps`` Python module, with libmpi.so.12 loaded (RTLD_GLOBAL) where it is found."""
    for path in _libmpi_candidates():
        if path.exists():
            ctypes.CDLL(str(path), mode=ctypes.RTLD_GLOBAL)
            break
    try:
        return importlib.import_module("lammps")
    except (ImportError, OSError) as failure:
        raise DemUnavailable(f"{EXTRA} ({failure})") from None


def new_lammps():
    """A quiet LAMMPS instance (no log file, no screen output)."""
    lammps = lammps_module()
    try:
        return lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    except OSError as failure:
        raise DemUnavailable(f"{EXTRA} ({failure})") from None
