from __future__ import annotations

import os

import pytest

# The tests render offscreen as the command does (a library user chooses their own back end).
os.environ.setdefault("MUJOCO_GL", "egl")

from astropark.expected.identification import fit_expected_model
from astropark.trials.preprocess import prepare_trial
from astropark.trials.reference import reference_trial


@pytest.fixture(scope="session")
def prepared_reference():
    return prepare_trial(reference_trial())


@pytest.fixture(scope="session")
def refined_reference(prepared_reference):
    return fit_expected_model(prepared_reference, method="refined")
