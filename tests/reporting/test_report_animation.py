"""The HTML report (rendered in headless Chromium where available) and the animations."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from astropark.config import ParkingConfig
from astropark.experiments.parking import run_parking
from astropark.reporting.animation import AnimationError, animate
from astropark.reporting.run_folder import write_run

CHROMIUM = next((c for c in ("chromium", "chromium-browser", "google-chrome") if shutil.which(c)), None)
CHROME_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def short_run(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("run")
    write_run(run_parking(ParkingConfig().replace({"scenario.duration_s": 0.3}), partial_record=True), d, figures=False)
    return d


@pytest.mark.parametrize("renderer", ["auto", "matplotlib"])
def test_animation_mp4_and_gif(short_run, renderer):
    import imageio.v2 as iio

    mp4, used = animate(short_run, fmt="mp4", renderer=renderer, out=short_run / f"a-{renderer}.mp4", fps=10)
    assert mp4.stat().st_size > 1000
    frames = iio.mimread(mp4)
    assert len(frames) >= 5 and np.std(frames[len(frames) // 2]) > 1.0  # not a blank frame
    if renderer == "matplotlib":
        assert used == "matplotlib"
    gif, _ = animate(short_run, fmt="gif", renderer="matplotlib", out=short_run / "a.gif", fps=5, size=(320, 240))
    assert gif.read_bytes()[:3] == b"GIF"


def test_animation_bad_inputs(tmp_path, short_run):
    from astropark.errors import ParameterError

    with pytest.raises(AnimationError, match="not a run folder"):
        animate(tmp_path)
    with pytest.raises(ParameterError, match="format"):
        animate(short_run, fmt="avi")


@pytest.mark.slow
def test_report_renders_in_headless_chromium(tmp_path):
    from astropark.reporting.report import build_report

    # a four-run envelope and no step study keep the test short; `make report` runs them in full
    spec = tmp_path / "envelope.toml"
    spec.write_text(
        '[sweep]\nname = "small-envelope"\n[fixed]\nscenario.duration_s = 1.2\nexpected.scaling = "travel-limited"\n'
        '[grid]\nscenario.v_x_m_s = [1.0716, 2.0]\nactuators.set = ["robot-arm", "human"]\n'
    )
    path = build_report(
        tmp_path / "report", animations=True, envelope_spec=spec, convergence=False, compare_samples=None
    )
    html = path.read_text()
    n_img = len(re.findall(r"<img ", html))
    assert n_img >= 15 and "Table" in html and "synthetic" in html.lower() and "parking envelope" in html
    assert 'src="data:image/' in html and 'src="http' not in html  # self-contained: every image embedded
    if CHROMIUM is None:
        pytest.skip(
            "Chromium is not installed (apt-get install chromium, or `make report`): "
            "the page was written but not rendered"
        )
    profile = tmp_path / "profile"
    dom = subprocess.run(
        [
            CHROMIUM,
            *CHROME_FLAGS,
            f"--user-data-dir={profile}",
            "--virtual-time-budget=15000",
            "--dump-dom",
            path.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert dom.returncode == 0, dom.stderr[-2000:]
    m = re.search(r'data-images="(\d+)" data-images-ok="(\w+)"', dom.stdout)
    assert m, "the page's load script did not run"
    assert int(m.group(1)) == n_img and m.group(2) == "yes", "some images did not render"
    shot = tmp_path / "shot.png"
    subprocess.run(
        [
            CHROMIUM,
            *CHROME_FLAGS,
            f"--user-data-dir={profile}",
            "--window-size=1200,3000",
            f"--screenshot={shot}",
            path.as_uri(),
        ],
        capture_output=True,
        timeout=120,
        check=True,
    )
    import imageio.v2 as iio

    img = iio.imread(shot)
    assert img.shape[0] >= 1000 and np.std(img) > 5.0


@pytest.mark.parametrize("renderer", ["auto", "matplotlib"])
def test_gif_frame_delay_and_overlay(short_run, renderer):
    """The GIF plays at the asked rate (its delay is written in ms), and frames carry a caption."""
    from PIL import Image

    from astropark.reporting.animation import caption, gif_frame_delay_ms

    gif, used = animate(
        short_run, fmt="gif", renderer=renderer, out=short_run / f"d-{renderer}.gif", fps=20, size=(320, 240)
    )
    with Image.open(gif) as im:
        assert im.info["duration"] == gif_frame_delay_ms(20) == 50
        im.seek(0)
        top = np.asarray(im.convert("RGB"))[:20, :160]
    assert top.std() > 5.0  # the caption's text is drawn in the top-left corner
    import pandas as pd

    row = pd.read_parquet(short_run / "trajectory.parquet").iloc[10]
    text = caption(row)
    assert text.startswith("t = 0.010 s") and "left" in text and "right" in text and " N" in text
    if shutil.which("chromium") is None:
        return
    assert used in ("mujoco", "matplotlib")
