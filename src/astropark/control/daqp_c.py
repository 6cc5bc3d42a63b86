"""DAQP's C solver, called through its own C interface with buffers kept between solves.

``daqp.solve`` (DAQP's Python interface) costs about 10 us a call for the contact QP's four
variables, and almost all of it is the Python wrapper: it reads seventeen settings from
keyword arguments, allocates the solution and the multipliers, and builds an info dict. The
solve itself takes a few microseconds. This module calls ``daqp_quadprog`` from the very
library the Python package loads, through :mod:`ctypes`, on a problem whose matrices, bounds
and solution buffers are allocated once (:class:`DaqpWorkspace`): the caller writes the
matrices in place and calls :meth:`DaqpWorkspace.solve`.

The structures below are those of DAQP 0.11.0 (``csrc/include/types.h`` and ``api.h`` of its
source distribution): ``DAQPProblem``, ``DAQPSettings`` and ``DAQPResult``. A C structure's
layout is not checked by anything at run time, so the binding is used only for the versions
listed in :data:`LAYOUT_VERSIONS` (``c_interface_available``); any other version falls back on
``daqp.solve``. The settings are DAQP's own defaults, filled in by ``daqp_default_settings``.
"""

from __future__ import annotations

import ctypes
import functools
from importlib import metadata

import daqp
import numpy as np

#: the DAQP versions whose structures are the ones below
LAYOUT_VERSIONS = frozenset({"0.11.0"})

_double_p = ctypes.POINTER(ctypes.c_double)
_int_p = ctypes.POINTER(ctypes.c_int)


class _Problem(ctypes.Structure):
    _fields_ = [
        ("n", ctypes.c_int),
        ("m", ctypes.c_int),
        ("ms", ctypes.c_int),
        ("H", _double_p),
        ("f", _double_p),
        ("A", _double_p),
        ("bupper", _double_p),
        ("blower", _double_p),
        ("sense", _int_p),
        ("break_points", _int_p),
        ("nh", ctypes.c_int),
        ("problem_type", ctypes.c_int),
    ]


class _Settings(ctypes.Structure):
    _fields_ = [
        *((name, ctypes.c_double) for name in ("primal_tol", "dual_tol", "zero_tol", "pivot_tol", "progress_tol")),
        ("cycle_tol", ctypes.c_int),
        ("iter_limit", ctypes.c_int),
        *(
            (name, ctypes.c_double)
            for name in (
                "fval_bound",
                "eps_prox",
                "eta_prox",
                "rho_soft",
                "rel_subopt",
                "abs_subopt",
                "sing_tol",
                "refactor_tol",
                "time_limit",
                "w_soft",
            )
        ),
        ("eq_reduction", ctypes.c_int),
        ("presolve", ctypes.c_int),
    ]


class _Result(ctypes.Structure):
    _fields_ = [
        ("x", _double_p),
        ("lam", _double_p),
        ("fval", ctypes.c_double),
        ("soft_slack", ctypes.c_double),
        ("exitflag", ctypes.c_int),
        ("iter", ctypes.c_int),
        ("nodes", ctypes.c_int),
        ("solve_time", ctypes.c_double),
        ("setup_time", ctypes.c_double),
    ]


def installed_version() -> str:
    """The installed DAQP's version ("" if its metadata cannot be read)."""
    try:
        return metadata.version("daqp")
    except metadata.PackageNotFoundError:
        return ""


@functools.cache
def c_interface_available() -> bool:
    """Whether the installed DAQP is one whose C structures this module knows and whose
    library exports ``daqp_quadprog`` and ``daqp_default_settings``."""
    if installed_version() not in LAYOUT_VERSIONS:
        return False
    try:
        _library()
    except (OSError, AttributeError):  # no such library, or not those functions
        return False
    return True


@functools.cache
def _library() -> ctypes.CDLL:
    lib = ctypes.CDLL(daqp.__file__)
    lib.daqp_quadprog.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    lib.daqp_quadprog.restype = None
    lib.daqp_default_settings.argtypes = [ctypes.c_void_p]
    lib.daqp_default_settings.restype = None
    return lib


class QpBuffers:
    """The buffers of one QP shape, ``minimise 0.5 x'Hx + f'x`` subject to
    ``lower <= (x[:n_simple]; A x) <= upper``: ``n`` variables, the first ``n_simple`` of them
    with simple bounds, and ``n_rows`` general constraint rows (DAQP's convention: the bounds
    hold the simple ones first). Write :attr:`hess`, :attr:`grad`, :attr:`rows`,
    :attr:`upper`, :attr:`lower` and :attr:`sense` in place, then call :meth:`solve`; the
    solution is in :attr:`x`. Made by :func:`workspace`."""

    def __init__(self, n: int, n_simple: int, n_rows: int) -> None:
        m = n_simple + n_rows
        self.hess = np.zeros((n, n))
        self.grad = np.zeros(n)
        self.rows = np.zeros((n_rows, n))
        self.upper = np.zeros(m)
        self.lower = np.zeros(m)
        self.sense = np.zeros(m, dtype=np.intc)
        self.x = np.zeros(n)
        self.lam = np.zeros(m)

    def solve(self) -> int:
        """Solve the problem the buffers hold now; DAQP's exit flag (1: optimal, 2: optimal
        with a soft constraint relaxed, below 1: no solution)."""
        raise NotImplementedError

    @property
    def solve_time_s(self) -> float:
        """DAQP's own time for the last solve, s (its setup and its iterations)."""
        raise NotImplementedError


class DaqpWorkspace(QpBuffers):
    """:class:`QpBuffers` solved by ``daqp_quadprog`` through DAQP's C interface.

    Raises:
        RuntimeError: the installed DAQP is not one whose C structures are known
            (:func:`c_interface_available`).
    """

    def __init__(self, n: int, n_simple: int, n_rows: int) -> None:
        if not c_interface_available():
            known = ", ".join(sorted(LAYOUT_VERSIONS))
            raise RuntimeError(f"DAQP's C structures are known for version {known}, found {installed_version()!r}")
        super().__init__(n, n_simple, n_rows)

        def ptr(a: np.ndarray, kind: type = _double_p) -> ctypes._Pointer:
            return a.ctypes.data_as(kind)

        m = n_simple + n_rows
        # (n, m, ms, H, f, A, bupper, blower, sense, break_points, nh, problem_type: 0 is a QP)
        self._problem = _Problem(n, m, n_simple, ptr(self.hess), ptr(self.grad), ptr(self.rows))
        self._problem.bupper, self._problem.blower = ptr(self.upper), ptr(self.lower)
        self._problem.sense = ptr(self.sense, _int_p)
        self._settings = _Settings()
        lib = _library()
        lib.daqp_default_settings(ctypes.byref(self._settings))
        self._result = _Result(ptr(self.x), ptr(self.lam))
        self._call = lib.daqp_quadprog
        self._args = (ctypes.addressof(self._result), ctypes.addressof(self._problem), ctypes.addressof(self._settings))

    def solve(self) -> int:  # noqa: D102 - as the parent's
        self._call(*self._args)
        return int(self._result.exitflag)

    @property
    def solve_time_s(self) -> float:  # noqa: D102 - as the parent's
        return float(self._result.solve_time + self._result.setup_time)


class PythonDaqpWorkspace(QpBuffers):
    """:class:`QpBuffers` solved through ``daqp.solve``, DAQP's Python interface: for a DAQP
    whose C structures are not known here."""

    def __init__(self, n: int, n_simple: int, n_rows: int) -> None:
        super().__init__(n, n_simple, n_rows)
        self._time_s = float("nan")

    def solve(self) -> int:  # noqa: D102 - as the parent's
        x, _, status, info = daqp.solve(self.hess, self.grad, self.rows, self.upper, self.lower, self.sense)
        self.x[:] = x
        self._time_s = float(info["solve_time"] + info["setup_time"])
        return int(status)

    @property
    def solve_time_s(self) -> float:  # noqa: D102 - as the parent's
        return self._time_s


def workspace(n: int, n_simple: int, n_rows: int, *, c_interface: bool | None = None) -> QpBuffers:
    """The buffers for one QP shape, solved through DAQP's C interface where the installed
    DAQP's structures are known (:func:`c_interface_available`), else through ``daqp.solve``;
    ``c_interface`` forces one or the other (True where it is not available raises
    RuntimeError)."""
    if c_interface is None:
        c_interface = c_interface_available()
    return DaqpWorkspace(n, n_simple, n_rows) if c_interface else PythonDaqpWorkspace(n, n_simple, n_rows)
