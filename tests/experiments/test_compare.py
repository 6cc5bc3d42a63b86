"""`astropark compare`: every controller on the same scenarios, on the sweep engine."""

from __future__ import annotations

import json

import pytest

from astropark.cli.main import main
from astropark.config.sections import CONTROLLER_KINDS
from astropark.experiments.compare import write_specs
from astropark.experiments.sweep import load_spec
from astropark.metrics.outcome import REASONS

KEYS = {
    "controller",
    "runs",
    "parked_fraction",
    "gamma_median",
    "gamma_q90",
    "peak_force_n_median",
    "touchdown_peak_force_n_median",
    "max_joint_torque_n_m_median",
    "peak_force_n_median_no_failure",
    "t_d_s_median",
    "travel_m_median",
    "failures",
}


def test_every_controller_meets_the_same_scenarios(tmp_path):
    """Each spec grids over the controllers; the Monte Carlo draws are shared by all of them."""
    specs = write_specs(tmp_path, samples=3)
    assert len(specs) == 8  # 7 distinct study cases (B.3 at 80 kg is B.2 at 2 m/s) + the Monte Carlo
    for spec in specs:  # each is written where it can be read and rerun as it is
        assert load_spec(tmp_path / f"{spec.name}.toml").fingerprint == spec.fingerprint
    mc = specs[-1].runs()
    assert len(mc) == 3 * len(CONTROLLER_KINDS)
    by_draw = {}
    for r in mc:
        by_draw.setdefault((r.scenario.v_x_m_s, r.scenario.mass_kg, r.contact.mu_s), set()).add(r.controller.kind)
    assert len(by_draw) == 3
    assert all(kinds == set(CONTROLLER_KINDS) for kinds in by_draw.values())


def test_a_subset_of_controllers_on_the_same_draws(tmp_path):
    """``--controllers``: only the named policies, on the draws all of them would meet."""
    from astropark.errors import ParameterError
    from astropark.experiments.compare import write_fault_specs

    some = write_specs(tmp_path / "a", samples=3, controllers=("paper", "humanoid"))[-1].runs()
    every = write_specs(tmp_path / "b", samples=3)[-1].runs()
    assert {r.controller.kind for r in some} == {"humanoid", "paper"}
    assert {r.hash for r in some} <= {r.hash for r in every}
    faults = write_fault_specs(tmp_path / "c", draws=2, controllers=("humanoid",))["none"].runs()
    assert {r.controller.kind for r in faults} == {"humanoid"}
    assert len(faults) == 2
    with pytest.raises(ParameterError, match="controllers must be among .* got pid"):
        write_specs(tmp_path / "d", samples=1, controllers=("humanoid", "pid"))


@pytest.mark.slow
def test_compare_json_contract_and_resume(tmp_path, capsys):
    argv = ["compare", "--samples", "1", "--json", "--out", str(tmp_path / "c"), "--workers", "2"]
    with pytest.raises(SystemExit) as exc:
        main(argv)
    first = capsys.readouterr()
    assert exc.value.code == 0, first.err
    rows = json.loads(first.out)
    assert [r["controller"] for r in rows] == list(CONTROLLER_KINDS)
    for r in rows:
        assert set(r) == KEYS | {"bar_fraction"}
        assert r["runs"] == 8
        assert set(r["failures"]) <= set(REASONS) - {"parked"}
        assert 0.0 <= r["parked_fraction"] <= 1.0
        assert sum(r["failures"].values()) == round(r["runs"] * (1.0 - r["parked_fraction"]))
    # rerunning resumes: nothing runs again and the numbers are the same
    with pytest.raises(SystemExit):
        main(argv)
    again = json.loads(capsys.readouterr().out)
    assert again == rows


def test_the_fault_free_comparison_is_built_in():
    spec = load_spec("compare-ideal")
    runs = spec.runs()
    assert len(runs) == 100 * len(CONTROLLER_KINDS)
    assert all(r.sensing.estimator == "truth" and not r.sensing.active and r.sensing.delay_s == 0.0 for r in runs)
    assert all(r.controller.mass_error == 0.0 and r.controller.length_error == 0.0 for r in runs)


def test_one_fault_at_a_time_on_shared_draws(tmp_path):
    """The fault-by-fault specs: a fault-free spec and one per fault; within and across them
    every controller and level meets the same physical draws with the same noise seed."""
    from astropark.experiments.compare import FAULTS, write_fault_specs

    specs = write_fault_specs(tmp_path, draws=2)
    assert list(specs) == ["none", *FAULTS]
    physical = None
    for name, spec in specs.items():
        assert load_spec(tmp_path / f"{spec.name}.toml").fingerprint == spec.fingerprint
        runs = spec.runs()
        levels = FAULTS[name][1] if name in FAULTS else (None,)
        assert len(runs) == 2 * len(CONTROLLER_KINDS) * len(levels)
        draws = {
            (r.scenario.v_x_m_s, r.scenario.v_y_m_s, r.scenario.mass_kg, r.contact.mu_s, r.sensing.seed) for r in runs
        }
        assert len(draws) == 2
        physical = physical or draws
        assert draws == physical, name
        if name in FAULTS:
            key = FAULTS[name][0]
            assert {r.get(key) for r in runs} == set(levels)
        else:  # no fault at all
            assert all(not r.sensing.active and r.sensing.delay_s == 0 and r.actuators.delay_s == 0 for r in runs)


def test_fault_summary_counts_each_cell():
    import pandas as pd

    from astropark.experiments.compare import summarize_faults

    df = pd.DataFrame(
        {
            "fault": ["none"] * 4 + ["sensing delay (s)"] * 4,
            "level": [0.0] * 4 + [0.005] * 4,
            "controller.kind": ["humanoid", "humanoid", "paper", "paper"] * 2,
            "limit_reason": ["parked", "parked", "parked", "bounce", "bounce", "parked", "bounce", "touchdown"],
        }
    )
    rows = {(r["fault"], r["controller"]): r for r in summarize_faults(df)}
    assert rows[("none", "humanoid")]["parked_fraction"] == 1.0
    assert rows[("none", "paper")]["failures"] == {"bounce": 1}
    assert rows[("sensing delay (s)", "humanoid")]["parked_fraction"] == 0.5
    assert rows[("sensing delay (s)", "paper")] == {
        "fault": "sensing delay (s)",
        "level": 0.005,
        "controller": "paper",
        "runs": 2,
        "parked_fraction": 0.0,
        "failures": {"bounce": 1, "touchdown": 1},
    }
