"""The embedded reference human trial: a *synthetic* parking by a physiological arm model.

The paper's raw human data are not public. The package ships a synthetic trial made by an arm
model that is deliberately **not** the expected model, so that fitting the expected model to
it is a real identification problem:

- The body (subject + sled, ``mass_kg`` in all) rides on the air bearing. Like a human
  reaching for a handrail, the model "catches" the rail: the arm muscles bring the hands
  and forearms (``hand_mass_kg``) to rest on the rail just before the load comes on, so the
  contact force then decelerates the trunk + sled alone (``mass_kg - hand_mass_kg``). This
  is why the torso's deceleration peak exceeds f_max / m, as in the paper's human
  (-3.238 m/s^2 against -247.0 / 80.0 = -3.09 m/s^2). 3.7 kg is about the two forearms and
  hands plus a share of the upper arms of a 71.8 kg subject (de Leva 1996 segment masses).
- The arms are a nonlinear viscoelastic element. A stretch-reflex activation ``u(t)`` (a
  smooth cubic ramp from 0 to 1 starting after ``reflex_delay_s`` and lasting
  ``handover_s``) hands the load over from the tendon-like stiffening spring
  ``K x (1 + x / x_ref)`` to the muscles' co-contraction: a viscous term with a damping
  that grows with time, ``C0 (1 + t / tau_c) v``, and a yield force ``F_y tanh(v / v_eps)``
  (muscle short-range stiffness and grip friction). The yield term makes the body come to a
  real stop in finite time, as a human does, where a pure damper only decays.
- The hands can push but not pull: f = max(0, arm force).

Instruments (as in the paper: ATI Omega160 force sensor, Motion Analysis Hawk cameras) are
modelled at 1 kHz on a common clock with white noise (0.3 N on the force, 0.1 mm on the
torso marker), a small force-sensor offset, an arbitrary clock origin and a free-flight
segment before contact.

``K``, ``C0``, ``F_y`` and the handover time are calibrated (``calibrate``) so that the clean features match the
paper's human (Table IV): v0 = 1.0716 m/s, f_max = 247.0 N, t_d = 0.785 s, s = 0.3373 m.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from functools import lru_cache
from importlib import resources

import numpy as np
from scipy import integrate, optimize

from ..constants import PAPER_HUMAN_MASS_KG, PAPER_HUMAN_V0_M_S, TABLE_IV
from ..errors import ParameterError, PhysicsError, require_non_negative, require_positive, show
from .features import Features, extract_features
from .record import ParkingRecord
from .trial import Trial, read_trial_csv, write_trial_csv

REFERENCE_FILE = "reference_trial.csv"
DEFAULT_SEED = 20240611


@dataclass(frozen=True)
class ArmModelParams:
    """Parameters of the synthetic human (SI units; see the module docstring).

    The defaults of ``k_n_per_m``, ``c0_n_s_per_m`` and ``yield_force_n`` are the values
    found by :func:`calibrate` for the paper's human.
    """

    mass_kg: float = PAPER_HUMAN_MASS_KG
    v0_m_s: float = PAPER_HUMAN_V0_M_S
    hand_mass_kg: float = 3.7
    k_n_per_m: float = 671.9329121643561
    x_ref_m: float = 0.15
    reflex_delay_s: float = 0.09
    handover_s: float = 0.2440847446298838
    c0_n_s_per_m: float = 129.73965986837894
    tau_c_s: float = 0.30
    yield_force_n: float = 15.982894370302667
    v_eps_m_s: float = 0.004

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if name == "reflex_delay_s" or name == "hand_mass_kg":
                require_non_negative(name, value)
            else:
                require_positive(name, value)
        if self.hand_mass_kg >= self.mass_kg:
            raise ParameterError(f"hand_mass_kg={show(self.hand_mass_kg)} must be below mass_kg={show(self.mass_kg)}")

    @property
    def trunk_mass_kg(self) -> float:
        """Mass decelerated by the contact force (trunk + sled), kg."""
        return self.mass_kg - self.hand_mass_kg


def _activation(t: float | np.ndarray, p: ArmModelParams) -> np.ndarray:
    u = np.clip((np.asarray(t) - p.reflex_delay_s) / p.handover_s, 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def arm_force_n(t: float | np.ndarray, x: float | np.ndarray, v: float | np.ndarray, p: ArmModelParams) -> np.ndarray:
    """Contact force of the synthetic arm model (>= 0), N."""
    u = _activation(t, p)
    spring = p.k_n_per_m * np.asarray(x) * (1.0 + np.asarray(x) / p.x_ref_m)
    damper = p.c0_n_s_per_m * (1.0 + np.asarray(t) / p.tau_c_s) * np.asarray(v)
    yield_f = p.yield_force_n * np.tanh(np.asarray(v) / p.v_eps_m_s)
    return np.maximum(0.0, (1.0 - u) * spring + u * (damper + yield_f))


def simulate_arm(p: ArmModelParams, *, duration_s: float = 1.5, rate_hz: float = 1000.0) -> ParkingRecord:
    """Clean (noise-free) parking of the arm model, sampled at ``rate_hz`` from contact."""

    def rhs(t: float, y: np.ndarray) -> list[float]:
        return [y[1], -float(arm_force_n(t, y[0], y[1], p)) / p.trunk_mass_kg]

    t = np.arange(int(round(duration_s * rate_hz)) + 1) / rate_hz
    sol = integrate.solve_ivp(
        rhs, (0.0, t[-1]), [0.0, p.v0_m_s], t_eval=t, method="LSODA", rtol=1e-10, atol=1e-12, max_step=1e-3
    )
    if not sol.success or not np.all(np.isfinite(sol.y)):
        raise PhysicsError(f"arm model integration failed: {sol.message}")
    x, v = sol.y
    f = arm_force_n(t, x, v, p)
    return ParkingRecord(
        time_s=t,
        force_n=f,
        position_m=x,
        velocity_m_s=v,
        acceleration_m_s2=-f / p.trunk_mass_kg,
        mass_kg=p.mass_kg,
        label="synthetic human (clean)",
    )


#: Calibration targets (paper's human, Table IV): (feature, value).
TARGETS = {
    "peak_force_n": TABLE_IV["peak_force_n"][0],
    "stabilization_time_s": TABLE_IV["stabilization_time_s"][0],
    "parking_distance_m": TABLE_IV["parking_distance_m"][0],
}


def calibrate(start: ArmModelParams | None = None) -> ArmModelParams:
    """Solve for (K, C0, F_y, handover time) so that the clean features hit :data:`TARGETS`."""
    p0 = start or ArmModelParams()

    def make(z: np.ndarray) -> ArmModelParams:
        return replace(
            p0,
            k_n_per_m=float(np.exp(z[0])),
            c0_n_s_per_m=float(np.exp(z[1])),
            yield_force_n=float(np.exp(z[2])),
            handover_s=float(np.exp(z[3])),
        )

    def resid(z: np.ndarray) -> np.ndarray:
        f = extract_features(simulate_arm(make(z), rate_hz=5000.0))
        if not f.stopped:
            return np.full(len(TARGETS), 10.0)
        return np.array([getattr(f, k) / v - 1.0 for k, v in TARGETS.items()])

    z0 = np.log([p0.k_n_per_m, p0.c0_n_s_per_m, p0.yield_force_n, p0.handover_s])
    sol = optimize.least_squares(resid, z0, x_scale=1.0, diff_step=1e-3, xtol=1e-10, ftol=1e-10)
    return make(sol.x)


def clean_reference_features(p: ArmModelParams | None = None) -> Features:
    """Features of the clean arm-model signals (the values the noisy trial should give)."""
    return extract_features(simulate_arm(p or ArmModelParams()))


def generate_trial(
    p: ArmModelParams | None = None,
    *,
    seed: int = DEFAULT_SEED,
    rate_hz: float = 1000.0,
    force_noise_n: float = 0.3,
    position_noise_m: float = 1e-4,
    force_offset_n: float = 0.2,
    pre_contact_s: float = 0.4,
    post_contact_s: float = 1.5,
    clock_origin_s: float = 3.2171,
    lab_position_m: float = 1.2043,
    source: str = "synthetic reference trial",
) -> Trial:
    """A noisy synthetic trial from the arm model, as the instruments would record it.

    Contact happens between samples (at ``clock_origin_s + pre_contact_s`` plus a random
    sub-sample shift), before which the body flies freely at v0.
    """
    p = p or ArmModelParams()
    require_positive("rate_hz", rate_hz)
    require_non_negative("force_noise_n", force_noise_n)
    require_non_negative("position_noise_m", position_noise_m)
    rng = np.random.default_rng(seed)
    fine = simulate_arm(p, duration_s=post_contact_s + 0.01, rate_hz=20 * rate_hz)
    shift = float(rng.uniform(0.0, 1.0 / rate_hz))
    n = int(round((pre_contact_s + post_contact_s) * rate_hz))
    t_rel = np.arange(n) / rate_hz - pre_contact_s + shift  # time since contact
    pre = t_rel < 0
    x = np.where(pre, p.v0_m_s * t_rel, np.interp(t_rel, fine.time_s, fine.position_m))
    f = np.where(pre, 0.0, np.interp(t_rel, fine.time_s, fine.force_n))
    f_meas = f + force_offset_n + rng.normal(0.0, force_noise_n, n)
    x_meas = lab_position_m + x + rng.normal(0.0, position_noise_m, n)
    t_clock = clock_origin_s + np.arange(n) / rate_hz
    meta = {
        "synthetic": "true",
        "generator": "astropark.trials.reference.generate_trial (arm model, not the expected model)",
        "seed": str(seed),
        "true_contact_time_s": f"{clock_origin_s + pre_contact_s - shift:.9f}",
        "force_noise_n": repr(force_noise_n),
        "position_noise_m": repr(position_noise_m),
    }
    return Trial(time_s=t_clock, force_n=f_meas, position_m=x_meas, mass_kg=p.mass_kg, metadata=meta, source=source)


def write_reference(path: str, *, seed: int = DEFAULT_SEED) -> str:
    """Regenerate the reference trial file (the package's embedded copy is made this way)."""
    trial = generate_trial(seed=seed)
    write_trial_csv(
        trial,
        path,
        comments=[
            "SYNTHETIC reference human parking trial (the paper's raw data are not public).",
            "Made by astropark's arm model calibrated to the paper's human (Table IV); see astropark.trials.reference.",
            f"Regenerate: astropark make-reference --seed {seed} --out FILE",
        ],
    )
    return path


@lru_cache(maxsize=1)
def reference_trial() -> Trial:
    """The embedded synthetic reference trial (labelled synthetic in its metadata)."""
    ref = resources.files("astropark.trials") / "data" / REFERENCE_FILE
    with resources.as_file(ref) as path:
        trial = read_trial_csv(path)
    return replace(trial, source="reference (synthetic)")
