"""Progress by stages: plain lines with counts, reuse, an estimate and each stage's time."""

from __future__ import annotations

import io

from astropark.reporting.progress import PlainStages, SilentStages, stages_for


def test_plain_lines_give_counts_reuse_estimates_and_times():
    now = [0.0]
    out = io.StringIO()
    st = PlainStages(out, clock=lambda: now[0])
    st.stage("studies", 20, reused=10)
    for _ in range(10):
        now[0] += 2.0
        st.advance()
    st.stage("envelope", 4, unit="draws")
    now[0] += 1.0
    st.advance(4)
    st.close()
    lines = out.getvalue().splitlines()
    assert lines[0] == "astropark: [1] studies: 20 runs, 10 reused from the cache"
    # after 12 of 20 (10 reused, 2 run in 4 s): 8 left at 2 s each
    assert "astropark:     studies: 12/20 runs, about 16 s left" in lines
    assert "astropark:     studies: done in 20.0 s" in lines
    assert "astropark: [2] envelope: 4 draws" in lines
    assert lines[-1] == "astropark:     envelope: done in 1.0 s"


def test_a_pipe_gets_plain_lines_and_silence_says_nothing():
    assert isinstance(stages_for(io.StringIO()), PlainStages)
    st = SilentStages()
    st.stage("x", 3)
    st.advance()
    st.close()
