"""manta: submarine maneuvering toolkit.

Vehicle files and coefficient sets, virtual captive tests on the embedded panel solver, Ceres
fits with standard errors and covariances, the Feldman-form 6-DoF simulator (turning circles,
zig-zags, spirals, pull-outs, free simulation under a Python controller), stability indices and
the report. SI units throughout (angles in radians) except where a keyword says otherwise
(``rudder_deg``, ``drift_deg``, ...). Bad input raises :class:`InputError` (a ValueError) whose
message names the file, the key and the fault, as the command line does. See docs/python.md.
"""
from ._manta import *  # noqa: F401,F403
from ._manta import InputError  # noqa: F401
from ._manta import __doc__ as _core_doc  # noqa: F401

__all__ = [name for name in dir() if not name.startswith("_")]
