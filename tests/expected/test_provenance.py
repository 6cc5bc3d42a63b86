"""Which expected model a run gets: the configured human drives both the fit and the scaling."""

from __future__ import annotations

import pytest

from astropark.config import ExpectedConfig, ParkingConfig, ScenarioConfig
from astropark.expected.provenance import at_human_case, expected_model_for, fitted_model, load_human
from astropark.expected.scaling import damping_growth_ratio, paper_table_params, scale_paper
from astropark.trials.reference import ArmModelParams, generate_trial
from astropark.trials.trial import write_trial_csv


@pytest.fixture(scope="module")
def other_human(tmp_path_factory):
    """A human who brakes harder than the reference (more damping growth)."""
    p = tmp_path_factory.mktemp("human") / "other.csv"
    write_trial_csv(generate_trial(ArmModelParams(c0_n_s_per_m=1.3 * ArmModelParams().c0_n_s_per_m), seed=5), p)
    return ExpectedConfig(human_trial=str(p))


def test_the_configured_human_scales_its_own_model(other_human):
    human = load_human(other_human)
    fit = fitted_model(human)
    reference_fit = fitted_model(load_human())
    assert damping_growth_ratio(fit) != pytest.approx(damping_growth_ratio(reference_fit), rel=0.01)
    scenario = ScenarioConfig(mass_kg=70.0, v_x_m_s=1.4)
    model = expected_model_for(scenario, other_human, human, s_max_m=0.433)
    assert model == scale_paper(70.0, 1.4, growth_ratio=damping_growth_ratio(fit))


def test_at_the_humans_own_case_the_robot_follows_its_fit(other_human):
    human = load_human(other_human)
    fit = fitted_model(human)
    scenario = ScenarioConfig(mass_kg=fit.mass_kg, v_x_m_s=fit.v0_m_s * 1.005)
    assert at_human_case(scenario, fit)
    assert expected_model_for(scenario, other_human, human, s_max_m=0.433) == fit.replace(v0_m_s=scenario.v_x_m_s)


def test_printed_tables_only_stand_for_the_reference_human(other_human):
    scenario = ScenarioConfig(mass_kg=80.0, v_x_m_s=2.0)
    ref = expected_model_for(scenario, ExpectedConfig(), load_human(), s_max_m=0.433)
    assert ref == paper_table_params(80.0, 2.0)
    other = expected_model_for(scenario, other_human, load_human(other_human), s_max_m=0.433)
    assert other != paper_table_params(80.0, 2.0)


def test_trial_and_fit_are_computed_once_per_process(other_human):
    assert load_human(other_human) is load_human(other_human)
    human = load_human(other_human)
    assert fitted_model(human) is fitted_model(human)
    assert load_human(ExpectedConfig()) is load_human(ParkingConfig().expected)


def test_missing_human_file_names_the_key(tmp_path):
    from astropark.errors import ParameterError

    with pytest.raises(ParameterError, match="expected.human_trial: trial file not found"):
        load_human(ExpectedConfig(human_trial=str(tmp_path / "none.csv")))
