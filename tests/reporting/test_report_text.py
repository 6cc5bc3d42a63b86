"""The report's legend names every limit reason the outcome can give, and nothing else."""

from __future__ import annotations

from astropark.metrics.outcome import REASONS
from astropark.reporting.plotting import REASON_COLORS
from astropark.reporting.report import REASON_LEGEND, share_se


def test_the_legend_and_the_colours_cover_the_reasons():
    assert list(REASON_LEGEND) == list(REASONS)
    assert list(REASON_COLORS) == list(REASONS)


def test_share_and_standard_error():
    p, se = share_se(9, 200)
    assert p == 0.045
    assert abs(se - 0.01466) < 1e-4
