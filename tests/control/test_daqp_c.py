"""DAQP's C interface (:mod:`astropark.control.daqp_c`) against its Python one, ``daqp.solve``."""

from __future__ import annotations

import inspect
import math

import daqp
import numpy as np
import pytest

from astropark.control import daqp_c
from astropark.control.contact_qp import ContactQP, HandState, hand_rows


def test_the_installed_daqp_is_one_whose_structures_are_known():
    """The C interface is what the controller uses here: a DAQP whose structures differ would
    fall back on the slower Python interface without a word, so the pinned version is held."""
    assert daqp_c.c_interface_available(), daqp_c.installed_version()
    assert isinstance(daqp_c.workspace(2, 2, 4), daqp_c.DaqpWorkspace)


def test_the_settings_read_through_the_structure_are_daqps_documented_defaults():
    """A structure laid out wrong reads garbage: every field of the settings DAQP fills in
    must be the default its Python interface declares for the keyword of the same name."""
    work = daqp_c.DaqpWorkspace(2, 2, 1)
    declared = inspect.signature(daqp.solve).parameters
    for name, _ in daqp_c._Settings._fields_:
        assert getattr(work._settings, name) == pytest.approx(declared[name].default, rel=1e-12), name


def _random_problem(rng, n, n_rows, work):
    g = rng.normal(size=(n, n))
    work.hess[:] = g @ g.T + 0.1 * np.eye(n)
    work.grad[:] = rng.normal(size=n) * 10.0
    work.rows[:] = rng.normal(size=(n_rows, n))
    lo = rng.uniform(-3.0, 0.0, size=n + n_rows)
    hi = rng.uniform(0.0, 3.0, size=n + n_rows)
    free = rng.random(n + n_rows) < 0.3
    lo[free], hi[free] = -1e30, 1e30
    work.lower[:], work.upper[:] = lo, hi


@pytest.mark.parametrize("seed", range(20))
def test_c_and_python_interfaces_solve_the_same_problems(seed):
    rng = np.random.default_rng(seed)
    n, n_rows = int(rng.integers(1, 6)), int(rng.integers(0, 8))
    c_work, py_work = daqp_c.DaqpWorkspace(n, n, n_rows), daqp_c.PythonDaqpWorkspace(n, n, n_rows)
    _random_problem(np.random.default_rng(seed), n, n_rows, c_work)
    _random_problem(np.random.default_rng(seed), n, n_rows, py_work)
    assert c_work.solve() == py_work.solve() == 1
    np.testing.assert_allclose(c_work.x, py_work.x, rtol=1e-10, atol=1e-10)
    assert math.isfinite(c_work.solve_time_s) and c_work.solve_time_s >= 0.0


def test_an_infeasible_problem_says_so_and_a_soft_constraint_gives_way():
    """x >= 1 and x <= -1: no solution (exit flag below 1) through either interface; made
    soft (sense 8), the lower bound gives way and the flag says a soft one was relaxed."""
    for work in (daqp_c.DaqpWorkspace(1, 1, 1), daqp_c.PythonDaqpWorkspace(1, 1, 1)):
        work.hess[:] = 1.0
        work.grad[:] = 0.0
        work.rows[:] = 1.0
        work.lower[:] = (1.0, -1e30)
        work.upper[:] = (1e30, -1.0)
        assert work.solve() < 1
        work.sense[0] = 8
        assert work.solve() == 2
        assert work.x[0] == pytest.approx(-1.0, abs=1e-6)


def test_the_contact_qp_is_the_same_through_either_interface():
    rng = np.random.default_rng(7)
    c_qp, py_qp = ContactQP(c_interface=True), ContactQP(c_interface=False)
    for _ in range(30):
        hands = [
            HandState(
                (rng.uniform(0.35, 0.65), side * rng.uniform(0.15, 0.25)),
                ((rng.uniform(-0.3, 0.3), rng.uniform(0.05, 0.35)), (rng.uniform(0.2, 0.7), rng.uniform(0.05, 0.35))),
                (rng.uniform(-5, 5), rng.uniform(-5, 5)),
                ((-rng.uniform(20, 120), rng.uniform(20, 120)), (-rng.uniform(20, 120), rng.uniform(20, 120))),
            )
            for side in (1.0, -1.0)
        ]
        rows = hand_rows(hands)
        kw = dict(
            total_normal_n=float(rng.uniform(0.0, 300.0)),
            tangential_n=float(rng.uniform(-60.0, 60.0)),
            moment_n_m=float(rng.uniform(-40.0, 40.0)),
            mu_s=float(rng.uniform(0.4, 1.0)),
            min_normal_n=float(rng.uniform(0.0, 10.0)),
        )
        a, b = c_qp.solve(rows, **kw), py_qp.solve(rows, **kw)
        assert a.status == b.status
        np.testing.assert_allclose(a.normal_n + a.tangential_n, b.normal_n + b.tangential_n, rtol=1e-9, atol=1e-9)
