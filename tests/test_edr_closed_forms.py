"""The simulated event data recorder (issue 24) against closed forms.

* Pre-crash speed: a straight braking approach (reaction, brake lag, constant braking) read by the
  module at the sample instants against the closed form of its speed; a locked wheel reads zero
  while the CG still moves, a rolling one its ground speed.
* Crash pulse: a collinear frontal into a stopped car, e = 0, one area stiffness: the maximum
  delta-V is ``m2 / (m1 + m2)`` times the closing speed, and the pulse is the compression of a
  linear spring (derivation in :func:`test_collinear_pulse_is_the_quarter_sine_of_a_linear_spring`):
  with e = 0 the compression's quarter of the spring's sine; with e = 1 the unloading adds the second
  quarter, and the pulse is the half-sine of duration ``pi sqrt(m_eff / k_eff)``.
* The module point: the yaw terms of an accelerometer away from the CG.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from recon.result.edr import module_delta_v, precrash_at
from recon.result.run import simulate
from recon.scene import scene_from_dict

G = 9.81
CAR = {"mass": 1500.0, "yaw_inertia": 2500.0, "length": 4.5, "width": 1.8, "stiffness": 350e3, "wheelbase": 2.7}


def _approach(pre: dict, *, speed: float, mu: float = 0.8, rolling: float = 0.01) -> dict:
    """Car ``a`` heading +x, braking before it touches the side of a parked car ``b`` at t = 0."""
    a = dict(CAR, id="a", speed=speed, pre_impact=pre, rolling_resistance=rolling)
    b = dict(CAR, id="b", position=[0.0, 0.0], heading_deg=90.0, speed=0.0)
    return {"scene": {"name": "edr_braking"}, "road": {"mu": mu}, "simulation": {"duration": 0.3},
            "vehicles": [a, b],
            "placement": {"striking": "a", "corner": "front-left", "struck": "b", "side": "left", "offset": 0.9,
                          "angle_deg": -90.0}}


def _braking_speed(t: np.ndarray, *, v_c: float, t_reaction: float, reaction: float, lag: float, b: float,
                   mu: float, rolling: float) -> np.ndarray:
    """The closed form of the speed of straight braking that reaches ``v_c`` at t = 0.

    From the reaction point ``t_reaction`` (the tires act from there: rolling resistance c g) the
    response begins ``reaction`` later, at t_s; the braking fraction rises linearly to b over
    ``lag`` (the deceleration b mu g (t - t_s) / lag on top of c g), then holds: deceleration
    b mu g + c g. Before the reaction point the vehicle moves at constant velocity. So
    ``v(t) = v_c + integral from t to 0 of a(s) ds``."""
    t_s = t_reaction + reaction

    def integral(t1: float) -> float:  # of the deceleration from t_reaction to t1
        t1 = max(t1, t_reaction)
        out = rolling * G * (t1 - t_reaction)
        ramp = min(max(t1 - t_s, 0.0), lag)
        out += b * mu * G * ramp * ramp / (2.0 * lag)
        out += b * mu * G * max(t1 - t_s - lag, 0.0)
        return out

    return np.array([v_c + integral(0.0) - integral(float(x)) for x in t])


def test_braking_approach_reads_its_closed_form_speeds() -> None:
    """ABS-like braking (0.8 of mu: the wheels keep rolling) read at Part 563's 2 Hz from -5 s."""
    pre = {"duration": 3.0, "reaction_time": 1.0, "brake_lag": 0.2, "braking": 0.8}
    result = simulate(scene_from_dict(copy.deepcopy(_approach(pre, speed=12.5)))).to_dict()
    record = result["vehicles"]["a"]["recorder"]
    assert record["first_contact"] == 0.0
    tau = np.arange(-5.0, 0.01, 0.5)
    speed, brake, _ = precrash_at(record, tau)
    exact = _braking_speed(tau, v_c=12.5, t_reaction=-3.0, reaction=1.0, lag=0.2, b=0.8, mu=0.8, rolling=0.01)
    # the run's symplectic Euler steps (5 ms) hold each step's deceleration: exact at the step times to
    # rounding but within the lag, whose ramp each step samples at its start (b mu g dt / 2 at most)
    assert np.max(np.abs(speed - exact)) < 0.8 * 0.8 * G * 0.005
    assert speed[-1] == pytest.approx(12.5, abs=1e-6)
    assert exact[0] == pytest.approx(12.5 + 0.01 * G * 3.0 + 0.8 * 0.8 * G * (1.9), rel=1e-12)
    assert list(brake > 0) == [bool(x > -2.0 + 1e-9) for x in tau]  # the switch from the response on


def test_a_locked_wheel_reads_zero_while_the_car_slides() -> None:
    """braking = 1 locks the wheels once the lag is over (brake_holds): from then on the module reads
    zero, while the CG still moves; rolling before, it reads the CG speed."""
    pre = {"duration": 2.0, "reaction_time": 0.5, "brake_lag": 0.3, "braking": 1.0}
    result = simulate(scene_from_dict(copy.deepcopy(_approach(pre, speed=10.0)))).to_dict()
    vehicle = result["vehicles"]["a"]
    record = vehicle["recorder"]
    rows = np.asarray(vehicle["trajectory"], dtype=float)
    before = rows[(rows[:, 0] < -1.2 - 1e-9)]  # rolling: before the wheels lock at -2 + 0.5 + 0.3 = -1.2 s
    after = rows[(rows[:, 0] > -1.2 + 0.006) & (rows[:, 0] <= 0.0)]
    read_before = precrash_at(record, before[:, 0])[0]
    read_after = precrash_at(record, after[:, 0])[0]
    cg_before = np.hypot(before[:, 4], before[:, 5])
    cg_after = np.hypot(after[:, 4], after[:, 5])
    assert np.max(np.abs(read_before - cg_before)) < 1e-9  # straight on, every wheel rolls at the CG speed
    assert np.all(read_after == 0.0)
    assert np.min(cg_after) == pytest.approx(10.0, abs=1e-6)  # the CG reaches the contact at 10 m/s, sliding
    # and the same approach braked at 0.9 (rolling): the module reads the CG's speed all the way
    rolled = simulate(scene_from_dict(copy.deepcopy(_approach(dict(pre, braking=0.9), speed=10.0)))).to_dict()
    rows = np.asarray(rolled["vehicles"]["a"]["trajectory"], dtype=float)
    rows = rows[rows[:, 0] <= 0.0]
    read = precrash_at(rolled["vehicles"]["a"]["recorder"], rows[:, 0])[0]
    assert np.max(np.abs(read - np.hypot(rows[:, 4], rows[:, 5]))) < 1e-9


def _collinear(m1: float, m2: float, v0: float, k: float, width: float, dt: float) -> dict:
    """Car ``a`` (m1, free body) at v0 along +x, square into the rear of a stopped car ``b`` (m2):
    both of one width, flat faces, one area stiffness k, restitution 0."""
    def car(vid: str, mass: float) -> dict:
        return {"id": vid, "mass": mass, "yaw_inertia": mass * (4.5 ** 2 + width ** 2) / 12.0, "length": 4.5,
                "width": width, "stiffness": k}

    return {"scene": {"name": "collinear"}, "impact": {"dt": dt, "restitution": 0.0, "mu": 0.5},
            "simulation": {"duration": 0.4},
            "vehicles": [dict(car("a", m1), speed=v0),
                         dict(car("b", m2), position=[0.0, 0.0], heading_deg=0.0, speed=0.0)],
            "placement": {"configuration": "front-to-rear", "striking": "a", "struck": "b"}}


def test_collinear_pulse_is_the_quarter_sine_of_a_linear_spring() -> None:
    """The crash pulse of a collinear frontal into a stopped car, e = 0, against its closed form.

    Derivation. Two flat faces of one width w meet square: the crushed region after an approach x
    is a rectangle, area ``S = w x``, and the paper's linear-plastic law (Eq. 6, 7) gives the
    force ``F = K S = K w x`` with ``K = k1 k2 / (k1 + k2)``: in compression a linear spring of
    ``k_eff = K w``. The relative motion is that of ``m_eff = m1 m2 / (m1 + m2)`` on it,
    ``x = (v0 / Omega) sin(Omega t)`` with ``Omega = sqrt(k_eff / m_eff)``, and compression ends when
    the approach stops, at ``Omega t = pi / 2``: a quarter of the spring's period 2 pi / Omega,
    ``T = (pi / 2) sqrt(m_eff / k_eff)``. With e = 0 the unloading gives nothing back (the plastic
    spring never pushes the bodies apart) and the impact ends there (Eq. 10). The striking car's
    delta-V is ``-(m2 / (m1 + m2)) v0 (1 - cos(Omega t))`` until T, then stays at
    ``-(m2 / (m1 + m2)) v0``; its acceleration is the rising quarter of a sine, cut off at its peak.

    The issue's "half-sine of duration pi sqrt(m_eff / k_eff)" is the elastic (e = 1) pulse: a
    linear spring loaded and unloaded. With e = 0 the pulse lasts half of that; this test holds
    the measured time of maximum delta-V to ``T`` and not to ``2 T``.
    """
    m1, m2, v0, k, width = 1500.0, 1000.0, 15.0, 350e3, 1.8
    result = simulate(scene_from_dict(_collinear(m1, m2, v0, k, width, dt=2e-4))).to_dict()
    record = result["vehicles"]["a"]["recorder"]
    assert record["first_contact"] == pytest.approx(0.0, abs=1e-12)
    m_eff = m1 * m2 / (m1 + m2)
    k_eff = 0.5 * k * width
    omega = math.sqrt(k_eff / m_eff)
    quarter = 0.5 * math.pi / omega
    dv_max = m2 / (m1 + m2) * v0
    fine = np.arange(0.0, 0.3, 1e-4)
    dvx, dvy = module_delta_v(record, (0.0, 0.0), 0.0, fine)
    size = np.abs(dvx)
    assert float(np.max(size)) == pytest.approx(dv_max, rel=0.02)
    assert np.max(np.abs(dvy)) < 1e-6 * dv_max  # collinear: no lateral delta-V
    t_max = float(fine[np.nonzero(size >= (1.0 - 1e-4) * np.max(size))[0][0]])
    assert t_max == pytest.approx(quarter, rel=0.02)
    assert t_max == pytest.approx(0.5 * math.pi * math.sqrt(m_eff / k_eff), rel=0.02)  # not pi sqrt(m_eff/k_eff)
    # the recorder's samples, every 10 ms, against the closed form of the pulse
    tau = np.arange(0.0, 0.25 + 1e-9, 0.01)
    sampled = module_delta_v(record, (0.0, 0.0), 0.0, tau)[0]
    exact = -dv_max * (1.0 - np.cos(omega * np.minimum(tau, quarter)))
    assert np.max(np.abs(sampled - exact)) < 0.02 * dv_max
    # and the impact report agrees on the end of compression
    impact = result["impacts"][0]
    assert impact["t_end"] - impact["t_start"] == pytest.approx(quarter, rel=0.02)


def test_elastic_collinear_pulse_is_the_half_sine_of_duration_pi_sqrt_m_over_k() -> None:
    """The issue's half-sine: with e = 1 the unloading law (:mod:`recon.simulation.impact.restitution`,
    ``F = F_max cos(w t)`` with ``w = F_max / P_r``) releases the linear spring of the compression
    along the same line: ``F_max = k_eff v0 / Omega`` and ``P_r = P_c = m_eff v0`` give ``w = Omega``.
    The acceleration is then a whole half-sine of duration ``pi sqrt(m_eff / k_eff)``, and the
    striking car's delta-V is ``-(1 + e) m2 / (m1 + m2) v0 (1 - cos(Omega t)) / 2`` up to it, then
    ``-(1 + e) m2 / (m1 + m2) v0``: twice the plastic one, at twice its time."""
    m1, m2, v0, k, width = 1500.0, 1000.0, 15.0, 350e3, 1.8
    doc = _collinear(m1, m2, v0, k, width, dt=2e-4)
    doc["impact"]["restitution"] = 1.0
    record = simulate(scene_from_dict(doc)).to_dict()["vehicles"]["a"]["recorder"]
    m_eff, k_eff = m1 * m2 / (m1 + m2), 0.5 * k * width
    omega = math.sqrt(k_eff / m_eff)
    half = math.pi * math.sqrt(m_eff / k_eff)
    dv_max = 2.0 * m2 / (m1 + m2) * v0
    fine = np.arange(0.0, 0.3, 1e-4)
    size = np.abs(module_delta_v(record, (0.0, 0.0), 0.0, fine)[0])
    assert float(np.max(size)) == pytest.approx(dv_max, rel=0.02)
    t_max = float(fine[np.nonzero(size >= (1.0 - 1e-4) * np.max(size))[0][0]])
    assert t_max == pytest.approx(half, rel=0.02)
    tau = np.arange(0.0, 0.25 + 1e-9, 0.01)
    sampled = module_delta_v(record, (0.0, 0.0), 0.0, tau)[0]
    exact = -0.5 * dv_max * (1.0 - np.cos(omega * np.minimum(tau, half)))
    assert np.max(np.abs(sampled - exact)) < 0.02 * dv_max


def test_collinear_pulse_converges_with_the_impact_step() -> None:
    """The maximum delta-V is exact at any step (momentum, and a plastic end), and the pulse's
    duration tends to the quarter period as the step falls."""
    m1, m2, v0, k, width = 1500.0, 1000.0, 15.0, 350e3, 1.8
    quarter = 0.5 * math.pi * math.sqrt((m1 * m2 / (m1 + m2)) / (0.5 * k * width))
    errors = []
    for dt in (2e-3, 5e-4):
        result = simulate(scene_from_dict(_collinear(m1, m2, v0, k, width, dt))).to_dict()
        record = result["vehicles"]["a"]["recorder"]
        size = np.abs(module_delta_v(record, (0.0, 0.0), 0.0, np.arange(0.0, 0.3, 1e-3))[0])
        assert float(np.max(size)) == pytest.approx(m2 / (m1 + m2) * v0, rel=1e-9)
        impact = result["impacts"][0]
        errors.append(abs(impact["t_end"] - impact["t_start"] - quarter))
    assert errors[1] < errors[0]
    assert errors[1] < 2.5 * 5e-4


def _record(t: np.ndarray, cx: np.ndarray, cy: np.ndarray, w: np.ndarray) -> dict:
    """A pulse record from the CG accelerometer's C and omega (W integrated by the trapezoid rule)."""
    ww = np.concatenate(([0.0], np.cumsum(0.5 * (w[1:] ** 2 + w[:-1] ** 2) * np.diff(t))))
    return {"pulse": [[float(a), float(b), float(c), float(d), float(e)] for a, b, c, d, e in zip(t, cx, cy, w, ww)]}


def test_module_point_adds_the_yaw_terms() -> None:
    """An accelerometer at r (body axes) reads a_CG + alpha z x r - omega^2 r: a module 1 m ahead of
    the CG of a body spinning at constant omega with its CG at rest reads -omega^2 t of delta-V
    along x (centripetal), and a sudden change of omega gives delta omega (-r_y, r_x)."""
    t = np.linspace(-0.1, 0.5, 601)
    spin = _record(t, np.zeros_like(t), np.zeros_like(t), np.full_like(t, 2.0))
    dvx, dvy = module_delta_v(spin, (1.0, 0.0), 0.0, np.array([0.1, 0.2]))
    assert dvx == pytest.approx([-0.4, -0.8], abs=1e-9)
    assert dvy == pytest.approx([0.0, 0.0], abs=1e-12)
    jump = _record(t, np.zeros_like(t), np.zeros_like(t), np.where(t < 0.0495, 0.0, 1.5))
    dvx, dvy = module_delta_v(jump, (0.5, 0.4), 0.0, np.array([0.04, 0.051]))
    assert dvy[0] == pytest.approx(0.0, abs=1e-12)
    centripetal = 0.5 * 1.5 ** 2 * 0.001 + 1.5 ** 2 * 0.001  # W from 0 to 0.051 s: the jump's step, then one at 1.5
    assert dvx[1] == pytest.approx(-1.5 * 0.4 - 0.5 * centripetal, abs=1e-9)
    assert dvy[1] == pytest.approx(1.5 * 0.5 - 0.4 * centripetal, abs=1e-9)
