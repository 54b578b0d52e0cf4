"""LAPACK's band routines ``dgbtrf`` and ``dgbtrs`` (SciPy's f2py wrappers; their complex kin
``zgbtrf`` and ``zgbtrs`` for :mod:`.radau`; the band Cholesky ``dpbtrf``, ``dpbtrs`` and
``zpbtrs`` for the mass matrix), loaded cheaply.

``import scipy.linalg`` costs a few tenths of a second (SciPy's array-API layer
touches every NumPy submodule, f2py and numpy.testing included), while the
reference engine needs only a few LAPACK routines.  Unless ``scipy.linalg`` is
already imported, :func:`routines` loads SciPy's compiled LAPACK module
``scipy/linalg/_flapack`` by itself (the same functions, in about 10 ms) and
falls back to ``scipy.linalg.lapack`` if that fails.
"""
from __future__ import annotations

import glob
import importlib.machinery
import importlib.util
import os
import sys

_MODULE = _ROUTINES = _COMPLEX_ROUTINES = _POSITIVE_ROUTINES = None


def _flapack():
    """SciPy's ``_flapack`` extension module, loaded from its file without ``scipy.linalg``'s package."""
    scipy_spec = importlib.util.find_spec("scipy")
    folder = os.path.join(os.path.dirname(scipy_spec.origin), "linalg")
    suffixes = importlib.machinery.EXTENSION_SUFFIXES
    path = next(p for s in suffixes for p in glob.glob(os.path.join(folder, "_flapack" + s)))
    loader = importlib.machinery.ExtensionFileLoader("scipy.linalg._flapack", path)
    module = importlib.util.module_from_spec(importlib.util.spec_from_file_location(
        "scipy.linalg._flapack", path, loader=loader))
    loader.exec_module(module)
    return module


def _module():
    """SciPy's LAPACK wrappers' module, loaded once."""
    global _MODULE
    if _MODULE is None:
        if "scipy.linalg" in sys.modules:
            from scipy.linalg import lapack as module  # only here: imported already, it costs nothing
        else:
            try:
                module = _flapack()
            except Exception:   # an unusual SciPy layout: the public module, at its cost
                from scipy.linalg import lapack as module  # only here: slow to import, the last resort
        _MODULE = module
    return _MODULE


def routines() -> tuple:
    """``(dgbtrf, dgbtrs)``: SciPy's wrappers of LAPACK's band LU factorisation and solve."""
    global _ROUTINES
    if _ROUTINES is None:
        _ROUTINES = (_module().dgbtrf, _module().dgbtrs)
    return _ROUTINES


def complex_routines() -> tuple:
    """``(zgbtrf, zgbtrs)``: the same for complex band matrices."""
    global _COMPLEX_ROUTINES
    if _COMPLEX_ROUTINES is None:
        _COMPLEX_ROUTINES = (_module().zgbtrf, _module().zgbtrs)
    return _COMPLEX_ROUTINES


def positive_routines() -> tuple:
    """``(dpbtrf, dpbtrs, zpbtrs)``: the band Cholesky factorisation and its solves, real and complex."""
    global _POSITIVE_ROUTINES
    if _POSITIVE_ROUTINES is None:
        _POSITIVE_ROUTINES = (_module().dpbtrf, _module().dpbtrs, _module().zpbtrs)
    return _POSITIVE_ROUTINES
