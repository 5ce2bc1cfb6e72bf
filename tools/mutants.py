"""Mutation testing of recon's physics: put one deliberate bug in at a time, see which test catches it.

Each mutant below is a small, physically meaningful bug -- the file, the exact source snippet,
its replacement, and the bug it models. For every mutant the tool copies the working tree into a
fresh temporary directory, makes the replacement there (never in the tree itself), and runs the
law tests on the copy (``-x -p no:cacheprovider``, the copy first on ``PYTHONPATH``):

1. the law tests, without the snapshot tests (``-m "not snapshot"``): a failure kills the mutant,
   and the first failing test is named;
2. if it survives them, the snapshot tests alone (``-m snapshot``: tests whose expected numbers
   were taken from a run of the code itself). A failure there is "killed only by a snapshot":
   the suite noticed that something changed, but no law says what is right.

A mutant whose run hangs past the timeout is killed by timeout, reported on its own. A snippet
that is not in the file (the code has moved on) or is there more than once is reported as "not
applied", never skipped in silence: edit or drop that mutant.

The law tests (``--suite laws``, the default) are the test files of ``LAW_TESTS``, fastest
first, so that most mutants die within seconds; ``--suite full`` runs the whole suite instead
(slower: about two minutes per surviving mutant on a 2-core machine). The score is the share of
the applied mutants killed by a law test.

    python tools/mutants.py                 # all mutants, the law tests, one at a time
    python tools/mutants.py --list          # the mutants and the bugs they model
    python tools/mutants.py --check         # only whether every snippet still applies
    python tools/mutants.py --only M05,M35 --jobs 2 --json out/mutants.json
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: the law tests, fastest first (``-x`` stops at the first failure, so order is speed)
LAW_TESTS = (
    "tests/test_law_residuals.py",
    "tests/test_law_compiled_step.py",
    "tests/test_edr_files.py",
    "tests/test_many_axles.py",
    "tests/test_law_trailers.py",
    "tests/test_law_tire_closed_forms.py",
    "tests/test_tire_models.py",
    "tests/test_law_contact_kinematics.py",
    "tests/test_crush_functions.py",
    "tests/test_law_rigid_impulse.py",
    "tests/test_law_rigid_contact.py",
    "tests/test_law_rigid_rewind.py",
    "tests/test_law_normal_speeds.py",
    "tests/test_law_collinear_symmetry.py",
    "tests/test_law_coulomb_friction.py",
    "tests/test_law_settings_reach_the_model.py",
    "tests/test_law_impact_end_and_tires.py",
    "tests/test_law_split_mu.py",
    "tests/test_law_wheel_forces.py",
    "tests/test_tire_phase.py",
    "tests/test_near_contact.py",
    "tests/test_impact_laws.py",
    "tests/test_crash3_restitution.py",
    "tests/test_restitution_law.py",
    "tests/test_paper_findings.py",
    "tests/test_vehicle_motion.py",
    "tests/test_many_bodies.py",
    "tests/test_after_impact.py",
    "tests/test_reconstruct.py",
    "tests/test_edr_residuals.py",
    "tests/test_edr_closed_forms.py",
    "tests/test_combined_rest.py",
    "tests/test_law_engaged.py",
    "tests/test_engaged_scene.py",
    "tests/test_validate_inverse.py",
    "tests/test_inverse_grid.py",
    "tests/test_posterior.py",
    "tests/test_engine_glue.py",
    "tests/test_pre_impact_compiled.py",
)

#: what the copy of the tree leaves out
IGNORE = shutil.ignore_patterns(".git", "out", ".hypothesis", ".pytest_cache", "*.egg-info", "build", "dist")


@dataclass(frozen=True)
class Mutant:
    """One deliberate bug: in ``file``, each ``find`` (exactly once) becomes its ``replace``."""

    id: str
    file: str
    bug: str
    edits: tuple[tuple[str, str], ...]


def _m(id: str, file: str, bug: str, *edits: tuple[str, str]) -> Mutant:
    return Mutant(id, file, bug, tuple(edits))


IMPACT = "recon/simulation/impact/"
CRUSH, INC, RIGID, CONTACT = (IMPACT + f for f in ("crush.py", "incremental.py", "rigid.py", "contact.py"))
CRASH3, UNLOADING, RESTING, KERNELS = (IMPACT + f for f in ("crash3.py", "restitution.py", "resting_contact.py",
                                                            "crush_kernels.py"))
VEHICLE, PHASE, DAMAGE = (f"recon/simulation/vehicle/{f}" for f in ("model.py", "kernels.py", "damage.py"))
WORLD, DRIVE, NEAR = (f"recon/simulation/engine/{f}" for f in ("world.py", "tires.py", "proximity.py"))
TIRES = "recon/simulation/tires/models.py"
FIT, RESIDUALS = "recon/analysis/reconstruct.py", "recon/analysis/residuals.py"
REPORT = "recon/result/impact_report.py"
EDR_FILES, EDR_RECORDER, EDR_RESIDUALS = "recon/scene/edr.py", "recon/result/edr.py", "recon/analysis/residuals.py"
WELD, WELDS = "recon/simulation/weld.py", "recon/simulation/engine/welds.py"
POSTERIOR, INVERSE = "recon/analysis/posterior.py", "recon/analysis/inverse.py"
OVERLAP = "recon/geometry/overlap_kernels.py"
STATICS, COUPLING, HITCHES = ("recon/scene/statics.py", "recon/simulation/vehicle/coupling.py",
                              "recon/simulation/engine/hitches.py")
LOADER = "recon/scene/toml_loader.py"

MUTANTS: tuple[Mutant, ...] = (
    # --- the crush model's pure functions (recon/simulation/impact/crush.py) ---------------------
    _m("M01", CRUSH, "the two plastic springs in parallel (K = k1 + k2) instead of in series (Eq. 6)",
       ("    return k1 * k2 / (k1 + k2)\n", "    return k1 + k2\n")),
    _m("M02", CRUSH, "Eq. 9 inverted: the stiffer vehicle takes the larger share of the crush",
       ("    return k2 / (k1 + k2)\n", "    return k1 / (k1 + k2)\n")),
    _m("M03", KERNELS, "Eq. 4: the sign of vehicle 2's yaw-rate term in the sliding velocity flipped",
       ("(u2x + w2 * -r2y)", "(u2x - w2 * -r2y)"), ("(u2y + w2 * r2x)", "(u2y - w2 * r2x)")),
    _m("M04", KERNELS, "Eq. 4: vehicle 1's rotation left out of the sliding velocity",
       ("(u1x + w1 * -r1y)", "(u1x + 0.0 * -r1y)"), ("(u1y + w1 * r1x)", "(u1y + 0.0 * r1x)")),
    _m("M05", KERNELS, "vehicle 2's rotation left out of the effective compliance (the rigid impulse too large)",
       ("i1, i2 = _inverse(inertia_1), _inverse(inertia_2)", "i1, i2 = _inverse(inertia_1), 0.0")),
    _m("M06", KERNELS, "vehicle 2's mass left out of the effective compliance",
       ("inv_m = _inverse(mass_1) + _inverse(mass_2)", "inv_m = _inverse(mass_1)")),
    _m("M07", KERNELS, "the tangential-normal coupling of the compliance with the wrong sign",
       ("w_tn = i1 * p1t * p1n + i2 * p2t * p2n", "w_tn = -(i1 * p1t * p1n + i2 * p2t * p2n)")),
    _m("M08", KERNELS, "the friction impulse between the bodies dropped entirely (Eq. 5)",
       ("    lim = mu * jn\n", "    lim = 0.0 * jn\n")),
    _m("M09", KERNELS, "friction always at mu J_n, even when that reverses the sliding (chatter, energy gain)",
       ("    return min(max(stick, -lim), lim)\n", "    return math.copysign(lim, stick)\n")),
    _m("M10", KERNELS, "friction pushing along the sliding instead of against it",
       ("stick = (g_t - w_tn * jn) / w_tt", "stick = -(g_t - w_tn * jn) / w_tt")),
    _m("M11", KERNELS, "no plastic unloading: the spring's full F_n dt even when it pushes the bodies apart",
       ("    if g_n - w_tn * jt - w_nn * jn >= 0.0:\n        return jt, jn\n", "    if True:\n        return jt, jn\n")),
    _m("M12", CRUSH, "the impact point at the centroid of vehicle 1's crushed part, off the interface (section 2.4)",
       ("return np.array(kernels.impact_point(*_stacked(interfaces), c1x, c1y, c2x, c2y))", "return np.array([c1x, c1y])")),
    # --- the incremental model (recon/simulation/impact/incremental.py) --------------------------
    _m("M13", INC, "F_n from this step's crushed area alone, not the accumulated sum (Eq. 7)",
       ("normal_force = k * state.total_crushed_area", "normal_force = k * split.area")),
    _m("M14", INC, "F_n with vehicle 1's stiffness instead of the series K (Eq. 6)",
       ("k = crush.combined_stiffness(a.stiffness, b.stiffness)", "k = a.stiffness")),
    _m("M15", INC, "the crush shares of the two vehicles swapped (Eq. 9)",
       ("share_a = crush.crush_share(a.stiffness, b.stiffness)", "share_a = crush.crush_share(b.stiffness, a.stiffness)")),
    _m("M16", INC, "the impact plane left in vehicle 1's body axes (not turned to the global frame)",
       ("plane = plane_a + a.angle", "plane = plane_a")),
    _m("M17", KERNELS, "the normal pointing from B into A (the spring pulls the bodies together)",
       ("    nx, ny = sin_p, -cos_p  # right of P -> Q: from A into B\n", "    nx, ny = -sin_p, cos_p  # right of P -> Q: from A into B\n")),
    _m("M18", INC, "[impact] interface_points never reaching the model (the default 16 always)",
       ("return cls(mu=float(settings.mu), interface_points=int(settings.interface_points),",
        "return cls(mu=float(settings.mu),")),
    _m("M19", INC, "[impact] mu never reaching the model (the default 0.5 always)",
       ("return cls(mu=float(settings.mu), interface_points=int(settings.interface_points),",
        "return cls(interface_points=int(settings.interface_points),")),
    _m("M20", INC, "the model's interface_points not used by the crush split (16 always)",
       ("share_a, self.interface_points,", "share_a, 16,")),
    _m("M21", INC, "a rigid body's outline cut and the deformable one's kept (the flags swapped)",
       ("share_a > 0.0, share_a < 1.0, shape_a.area", "share_a < 1.0, share_a > 0.0, shape_a.area")),
    _m("M22", KERNELS, "the lever arms of the two vehicles swapped in the step's sliding velocity (Eq. 3-4)",
       ("    gx, gy = sliding_velocity(avx, avy, aw, r1x, r1y, bvx, bvy, bw, r2x, r2y)\n",
        "    gx, gy = sliding_velocity(avx, avy, aw, r2x, r2y, bvx, bvy, bw, r1x, r1y)\n")),
    _m("M23", KERNELS, "the yaw inertias of the two vehicles swapped in the step's compliance",
       ("    w_tt, w_tn, w_nn = effective_compliance(am, aj, r1x, r1y, bm, bj, r2x, r2y, tx, ty, nx, ny)\n",
        "    w_tt, w_tn, w_nn = effective_compliance(am, bj, r1x, r1y, bm, aj, r2x, r2y, tx, ty, nx, ny)\n")),
    # --- the rigid model (recon/simulation/impact/rigid.py) --------------------------------------
    _m("M24", RIGID, "the restitution ignored: every rigid impact perfectly plastic",
       ("target_n = (1.0 + restitution) * g_n", "target_n = g_n")),
    _m("M25", RIGID, "the sliding impulse's normal part with the coupling term of the wrong sign",
       ("den = w_nn + sigma * mu * w_tn", "den = w_nn - sigma * mu * w_tn")),
    _m("M26", RIGID, "a sticking impulse accepted outside the friction cone",
       ("if jn >= 0.0 and abs(jt) <= mu * jn:", "if jn >= 0.0:")),
    _m("M27", RIGID, "the impulse applied at the end of the step, not at the instant of touch (dt-dependent)",
       ("tau = min(max(depth / approach, 0.0), dt) if approach > 0.0 else 0.0", "tau = 0.0")),
    _m("M28", RIGID, "a given impact plane's normal not turned to point from A into B",
       ("if float(n @ n_default) < 0.0:", "if False:")),
    _m("M29", RIGID, "[impact] restitution never reaching the rigid model",
       ("return cls(mu=float(settings.mu), restitution=restitution_setting(settings.restitution),",
        "return cls(mu=float(settings.mu), restitution=0.0,")),
    _m("M30", RIGID, "a sliding rigid impulse's friction along the sliding, not against it",
       ("        sigma = 1.0 if jt >= 0.0 else -1.0\n", "        sigma = -1.0 if jt >= 0.0 else 1.0\n")),
    # --- contact geometry and kernels ------------------------------------------------------------
    _m("M31", CONTACT, "points of vehicle 1's body axes turned to the global frame the wrong way round",
       ("@ rotation(a.angle).T + a.position", "@ rotation(a.angle) + a.position")),
    _m("M32", KERNELS, "the impact plane along the longest segment, not the length-weighted mean gradient (Eq. 11)",
       ("    return exact_sum(weighted) / exact_sum(lengths[:m])\n", "    return ref\n")),
    _m("M33", KERNELS, "the interface at the share's fraction of every line, not at the fraction that meets Eq. 9",
       ("                w = min(max(best, 0.0), 1.0)\n", "                w = share_1\n")),
    # --- the vehicle model (recon/simulation/vehicle/model.py) -----------------------------------
    _m("M34", VEHICLE, "friction zones looked up with the wheel positions rotated the wrong way",
       ("mu = mu_at(position[0] + c * px - s * py, position[1] + s * px + c * py)",
        "mu = mu_at(position[0] + c * px + s * py, position[1] - s * px + c * py)")),
    _m("M35", VEHICLE, "the slip angle with the wrong sign (the tires push the slip on)",
       ("alpha = math.atan2(wy, abs(wx))", "alpha = math.atan2(-wy, abs(wx))")),
    _m("M36", VEHICLE, "the yaw rate's contribution to the contact-patch velocity with the wrong sign",
       ("ux, uy = vbx - yaw_rate * py, vby + yaw_rate * px", "ux, uy = vbx + yaw_rate * py, vby - yaw_rate * px")),
    _m("M37", VEHICLE, "no rolling resistance on free wheels",
       ("+ wheels.rolling_resistance * load)", "+ 0.0 * load)")),
    _m("M38", VEHICLE, "a wheel's friction limit without the road's mu (mu = 1 everywhere)",
       ("        limit = mu * load\n", "        limit = load\n")),
    _m("M39", VEHICLE, "braking and cornering forces not kept inside the friction circle",
       ("room = math.sqrt(max(limit * limit - fx * fx, 0.0))", "room = limit")),
    _m("M40", VEHICLE, "the static axle loads swapped (the axle nearer the CG carries less)",
       ("front = mass * gravity * chassis.cg_to_rear_axle / chassis.wheelbase",
        "front = mass * gravity * chassis.cg_to_front_axle / chassis.wheelbase"),
       ("rear = mass * gravity * chassis.cg_to_front_axle / chassis.wheelbase",
        "rear = mass * gravity * chassis.cg_to_rear_axle / chassis.wheelbase")),
    _m("M41", VEHICLE, "longitudinal load transfer the wrong way (braking loads the rear axle)",
       ("axle = -0.5 * mh * accel_x / wheels.wheelbase", "axle = 0.5 * mh * accel_x / wheels.wheelbase")),
    _m("M42", VEHICLE, "lateral load transfer on the front axle to the inner wheel",
       ("return (max(fl + axle - front, 0.0), max(fr + axle + front, 0.0),",
        "return (max(fl + axle + front, 0.0), max(fr + axle - front, 0.0),")),
    _m("M43", VEHICLE, "the steered wheel frame turned the wrong way (steering left turns right)",
       ("wx, wy = cd * ux + sd * uy, -sd * ux + cd * uy", "wx, wy = cd * ux - sd * uy, sd * ux + cd * uy")),
    _m("M44", VEHICLE, "no limit on a wheel force that reverses its slip within a step (low-speed jitter)",
       ("limit = mass * abs(velocity) / dt", "limit = math.inf")),
    _m("M45", VEHICLE, "driver inputs held step-wise instead of interpolated linearly",
       ("f = (t - ts[k]) / (ts[k + 1] - ts[k])", "f = 0.0")),
    _m("M46", VEHICLE, "the after-impact body drag pushing along the velocity",
       ("return -magnitude * velocity[0] / speed, -magnitude * velocity[1] / speed",
        "return magnitude * velocity[0] / speed, magnitude * velocity[1] / speed")),
    # --- the tire models (recon/simulation/tires/models.py) --------------------------------------
    _m("M47", TIRES, "the Fiala tire's cornering stiffness 1.5 times too large",
       ("fx, fy = cx * sx / rolling, ca * sy / rolling", "fx, fy = cx * sx / rolling, 1.5 * ca * sy / rolling")),
    _m("M48", TIRES, "the Fiala brush law without its cubic term",
       ("limit * (3.0 * z - 3.0 * z * z + z * z * z)", "limit * (3.0 * z - 3.0 * z * z)")),
    _m("M49", TIRES, "Dugoff's lambda without the (1 - s) factor (combined slip too strong)",
       ("lam = limit * rolling / (2.0 * r)", "lam = limit / (2.0 * r)")),
    _m("M50", TIRES, "Dugoff's longitudinal stiffness replaced by the cornering stiffness",
       ("fx, fy = cx * s, ca * tan_a", "fx, fy = ca * s, ca * tan_a")),
    _m("M51", TIRES, "the linear tire never saturating at mu Fz",
       ("        if magnitude <= limit:\n", "        if True:\n")),
    _m("M52", TIRES, "the Magic Formula's D without the road's mu",
       ("return _against(sx, sy, mu * normal_load * abs(shape))", "return _against(sx, sy, normal_load * abs(shape))")),
    _m("M53", TIRES, "the Magic Formula's curvature factor E ignored (the peak moves)",
       ("shape = math.sin(self.C * math.atan(bx - self.E * (bx - math.atan(bx))))",
        "shape = math.sin(self.C * math.atan(bx))")),
    _m("M54", TIRES, "an absolute cornering_stiffness ignored (the per-load coefficient always)",
       ("ca = self.cornering_stiffness if self.cornering_stiffness > 0.0 else self.cornering_coefficient * load",
        "ca = self.cornering_coefficient * load")),
    _m("M55", TIRES, "the Coulomb tire's lateral force along the slip",
       ('"""Full sliding friction against the slip direction."""\n        sx, sy, _ = _slip_terms(slip_angle, slip_ratio)\n'
        "        return _against(sx, sy, mu * normal_load)",
        '"""Full sliding friction against the slip direction."""\n        sx, sy, _ = _slip_terms(slip_angle, slip_ratio)\n'
        "        return _against(sx, -sy, mu * normal_load)")),
    # --- the engine glue (recon/simulation/engine/) ----------------------------------------------
    _m("M56", WORLD, "the tires left on during the impact (the paper's assumption 1 switched off)",
       ("impact.tires_off = not result.approach_speed < TIRES_OFF_CLOSING_SPEED", "impact.tires_off = False")),
    _m("M57", WORLD, "the impact's t_end recorded one step late",
       ('impact.t_end = impact.t_last_contact if not latch and ended_by == "separation" else self.t',
        "impact.t_end = self.t")),
    _m("M58", WORLD, "vehicle 2's impulse applied at its CG, not at the impact point (no moment)",
       ("self.bodies[j].apply_impulse_at_world_point((jx, jy), point)",
        "self.bodies[j].apply_impulse_at_world_point((jx, jy), tuple(self.bodies[j].position))")),
    _m("M59", WORLD, "vehicle 1's reaction not opposite to vehicle 2's impulse (momentum not conserved)",
       ("self.bodies[i].apply_impulse_at_world_point((-jx, -jy), point)",
        "self.bodies[i].apply_impulse_at_world_point((-jx, jy), point)")),
    _m("M60", WORLD, "the impact model told twice the yaw inertia the bodies have",
       ("self._moments = [math.inf if self.obstacle[k] else b.moment for k, b in enumerate(self.bodies)]",
        "self._moments = [math.inf if self.obstacle[k] else 2.0 * b.moment for k, b in enumerate(self.bodies)]")),
    _m("M61", WORLD, "after a rewound impulse the bodies are not carried forward again (they jump back)",
       ("                body.position = body.position + body.velocity * tau\n"
        "                body.angle = body.angle + body.angular_velocity * tau\n",
        "                pass\n")),
    _m("M62", WORLD, "an obstacle given a finite mass in the impact model (it does not move in the engine)",
       ("_participant(id=spec.id, mass=math.inf, yaw_inertia=math.inf,", "_participant(id=spec.id, mass=2000.0, yaw_inertia=math.inf,")),
    _m("M63", DRIVE, "the wheel forces applied at the CG (no yaw moment from the tires)",
       ("body.apply_force_at_local_point(force, point)", "body.apply_force_at_local_point(force, (0.0, 0.0))")),
    _m("M64", DRIVE, "the CG acceleration never fed to the load transfer",
       ("self._accel = (fx / body.mass, fy / body.mass)", "self._accel = (0.0, 0.0)")),
    # --- damage and reconstruction ---------------------------------------------------------------
    _m("M65", DAMAGE, "the auto rule never jams a wheel",
       ("if d <= jam_distance:", "if d < 0.0:")),
    _m("M66", DAMAGE, "the crushed region taken the wrong way round (deformed minus original: empty)",
       ("return shapely.polygons(original).difference(shapely.polygons(deformed))",
        "return shapely.polygons(deformed).difference(shapely.polygons(original))")),
    _m("M67", RESIDUALS, "the fit's residual multiplied by its tolerance instead of divided",
       ('"scaled": r / scale', '"scaled": r * scale')),
    _m("M68", RESIDUALS, "evidence with a std met within one std instead of two",
       ("met = abs(r) <= (scale if e.bounded else 2.0 * scale)", "met = abs(r) <= scale")),
    _m("M69", RESIDUALS, "the rest-heading residual not wrapped to the shortest angle",
       ('d = (f["heading_deg"] - e.heading_deg + 180.0) % 360.0 - 180.0', 'd = f["heading_deg"] - e.heading_deg')),
    _m("M70", FIT, "the objective a sum of absolute scaled residuals, not of their squares",
       ('trial.objective = float(sum(s * s for s in scaled))', 'trial.objective = float(sum(abs(s) for s in scaled))')),
    _m("M71", RESIDUALS, "a passed point's distance to the path's infinite lines, not its segments",
       ("t = np.clip(((p - a) * ab).sum(axis=1) / denom, 0.0, 1.0)", "t = ((p - a) * ab).sum(axis=1) / denom")),
    _m("M72", RESIDUALS, "the impact-point evidence compared with where the impact ended, not began",
       ('impact["impact_point_path"][0] if', 'impact["impact_point_path"][-1] if')),
    # --- more of the vehicle and the impact ------------------------------------------------------
    _m("M73", VEHICLE, "a wheel's lateral share of the effective mass with the wrong lever arm (the no-reversal limit)",
       ("mass_lat=tuple(share / (1.0 / mass + px * px / yaw_inertia)", "mass_lat=tuple(share / (1.0 / mass + py * py / yaw_inertia)")),
    _m("M74", VEHICLE, "lateral load transfer on the rear axle to the inner wheel",
       ("max(rl - axle - rear, 0.0), max(rr - axle + rear, 0.0))", "max(rl - axle + rear, 0.0), max(rr - axle - rear, 0.0))")),
    _m("M75", VEHICLE, "the rear wheels steered instead of the front ones",
       ("steered=(True, True, False, False),", "steered=(False, False, True, True),")),
    _m("M76", INC, "the compression never reported over (the tires stay off until separation; no resting end)",
       ("compressing = j_n > 0.0 and j_n >= normal_force * dt * (1.0 - 1e-9)", "compressing = True")),
    # --- CRASH3 stiffness and restitution (recon/simulation/impact/crash3.py, restitution.py) ----
    _m("M77", CRASH3, "CRASH3's A ignored: no force from the first millimetre (the paper's spring with k = B)",
       ("    alone = lo.A * width + lo.B * area  # the weaker alone carries it\n",
        "    alone = lo.B * area  # the weaker alone carries it\n")),
    _m("M78", CRASH3, "the residual crush left at the dynamic crush (no rebound from A: CRASH3's G never springs back)",
       ("    offset = a / b\n    return max(0.0, math.sqrt((offset + dynamic) ** 2 - offset ** 2) - offset)",
        "    return float(dynamic)")),
    _m("M79", UNLOADING, "the unloading spring released too fast (twice the impulse per step, clipped at P_r)",
       ("    omega = peak_force / release\n", "    omega = 2.0 * peak_force / release\n")),
    _m("M80", UNLOADING, "the energy guard of the unloading dropped (it may give back all of the compression's work)",
       ("    return restitution * restitution * max(compression_work, 0.0)",
        "    return max(compression_work, 0.0)")),
    _m("M81", INC, "the unloading gives back e of the first compression only (a moving impact point's later approach lost)",
       ("        state.compression_impulse += j_n\n", "        state.compression_impulse += j_n if state.phase == COMPRESSION else 0.0\n")),
    _m("M82", CRASH3, "the face rule takes the farthest side of the box instead of the nearest",
       ("    return min(FACES, key=lambda f: gaps[f])", "    return max(FACES, key=lambda f: gaps[f])")),
    # --- the rigid model's lasting contact (recon/simulation/impact/resting_contact.py) ----------
    _m("M83", RESTING, "an old overlap pushed out at any cost: the restore impulses not capped by the energy the step dissipated",
       ("    share = _affordable(du, u_hold, (ma, ma, ia, mb, mb, ib), e0 - e_hold)", "    share = 1.0")),
    _m("M84", RIGID, "the lasting contact's impulses at the end of the step, not over it (a push's approach becomes overlap)",
       ("                          rewind=dt)", "                          rewind=0.0)")),
    _m("M85", RESTING, "one contact point per overlap (the deepest): a line contact held at one end",
       ("for t, m, d in points]", "for t, m, d in [max(points, key=lambda p: p[2])]]")),
    _m("M86", RESTING, "a frictional hold that gains energy kept (no frictionless fallback)",
       ("    if mu > 0.0 and energy(u_hold) > e0 * (1.0 + 1e-12):", "    if False:")),
    # --- the compiled tire phase (recon/simulation/vehicle/kernels.py): the vehicle model's bugs again ---
    _m("M87", PHASE, "compiled: the slip angle with the wrong sign (the tires push the slip on)",
       ("alpha = math.atan2(wy, abs(wx))", "alpha = math.atan2(-wy, abs(wx))")),
    _m("M88", PHASE, "compiled: the yaw rate's contribution to the contact-patch velocity with the wrong sign",
       ("ux, uy = vbx - yaw_rate * py, vby + yaw_rate * px", "ux, uy = vbx + yaw_rate * py, vby - yaw_rate * px")),
    _m("M89", PHASE, "compiled: no rolling resistance on free wheels",
       ("fx -= direction * (brake * limit + rolling * load)", "fx -= direction * (brake * limit + 0.0 * load)")),
    _m("M90", PHASE, "compiled: a wheel's friction limit without the road's mu",
       ("        limit = mu * load\n", "        limit = load\n")),
    _m("M91", PHASE, "compiled: braking and cornering forces not kept inside the friction circle",
       ("room = math.sqrt(_max(limit * limit - fx * fx, 0.0))", "room = limit")),
    _m("M92", PHASE, "compiled: longitudinal load transfer the wrong way (braking loads the rear axle)",
       ("axle = -0.5 * mh * accel_x / vehicle[V_WHEELBASE]", "axle = 0.5 * mh * accel_x / vehicle[V_WHEELBASE]")),
    _m("M93", PHASE, "compiled: no limit on a wheel force that reverses its slip within a step",
       ("    limit = mass * abs(velocity) / dt\n", "    limit = math.inf\n")),
    _m("M94", PHASE, "compiled: the wheel forces applied at the CG (no yaw moment from the tires)",
       ("gpx, gpy = ta * px + tc * py + tx, tb * px + td * py + ty", "gpx, gpy = tx, ty")),
    _m("M95", PHASE, "compiled: the CG acceleration never fed to the load transfer",
       ("        accel[0] = bx / vehicle[V_MASS]\n        accel[1] = by / vehicle[V_MASS]\n",
        "        accel[0] = 0.0\n        accel[1] = 0.0\n")),
    _m("M96", PHASE, "compiled: the after-impact body drag pushing along the velocity",
       ("drag_x, drag_y = -magnitude * vx / speed, -magnitude * vy / speed",
        "drag_x, drag_y = magnitude * vx / speed, magnitude * vy / speed")),
    _m("M97", PHASE, "compiled: driver inputs held step-wise instead of interpolated linearly",
       ("f = (t - inputs[a, 0]) / (inputs[b, 0] - inputs[a, 0])", "f = 0.0")),
    _m("M98", PHASE, "compiled: the linear tire never saturating at mu Fz",
       ("        if magnitude <= limit:\n            return -fx, -fy\n", "        if True:\n            return -fx, -fy\n")),
    _m("M99", PHASE, "compiled: the Magic Formula's curvature factor E ignored",
       ("shape = math.sin(p[1] * math.atan(bx - p[2] * (bx - math.atan(bx))))", "shape = math.sin(p[1] * math.atan(bx))")),
    _m("M100", PHASE, "compiled: Dugoff's lambda without the (1 - s) factor",
       ("lam = limit * rolling / (2.0 * r)", "lam = limit / (2.0 * r)")),
    _m("M101", PHASE, "compiled: the pose of the forces before pymunk's position update, not after",
       ("    x = x0 + (vx + 0.0) * dt\n    y = y0 + (vy + 0.0) * dt\n    angle = a0 + (w + 0.0) * dt\n    vehicle_wheel_forces(",
        "    x = x0\n    y = y0\n    angle = a0\n    vehicle_wheel_forces(")),
    _m("M102", PHASE, "compiled: a braked wheel held by its brake whatever the sliding (|v_x| <= b |v| dropped)",
       ("(brake > 0.0 and abs(wx) <= brake * speed)", "(brake > 0.0)")),
    # --- the near-contact test (recon/simulation/engine/proximity.py) ----------------------------
    _m("M103", NEAR, "near contact: the bodies' spin left out of how fast they can approach",
       ("reach = math.sqrt(dvx * dvx + dvy * dvy) + spin_i + abs(state[rj, 5]) * radii[j]",
        "reach = math.sqrt(dvx * dvx + dvy * dvy)")),
    _m("M104", NEAR, "near contact: only the 1 cm margin, not the step's approach",
       ("            allowed = reach * horizon + margin\n", "            allowed = margin\n")),
    _m("M105", NEAR, "outlines far apart when one holds the other (the containment test dropped)",
       ("    if _point_in_ring(a[0, 0], a[0, 1], b[:nb]) or _point_in_ring(b[0, 0], b[0, 1], a[:na]):\n        return 0.0\n",
        "")),
    # --- collinear faces: edges on both outlines (recon/simulation/impact/crush_kernels.py, rigid.py) ---
    _m("M106", KERNELS, "an overlap edge on both outlines given to one by rounding (its middle not a chain end)",
       ("        owners[i] = 2 if (d_a <= gap2 and d_b <= gap2) else (1 if d_a <= d_b else 0)",
        "        owners[i] = 1 if d_a <= d_b else 0")),
    _m("M107", KERNELS, "the corner lines along a shared side kept in the transverse lines (the interface folds)",
       ("        if (skip_first and i == 1 and n > 2) or (skip_last and i == n - 2 and n > 2):\n            continue\n",
        "")),
    _m("M108", RIGID, "the rigid first contact's plane always the chord (a flush side tilts it: the deepest corner chosen)",
       ("    if len(sizes) > 1 and sizes[face] >= FLAT_FACE * sizes.sum():", "    if False:")),
    _m("M109", UNLOADING, "a speed-dependent restitution read at the first row whatever the closing speed",
       ("    v = abs(float(closing_speed))\n", "    v = 0.0\n")),
    # --- what an impact did at its impact point (recon/result/impact_report.py) ---------------------
    _m("M110", REPORT, "the separation speed read at the record's last step (a lasting contact's resultant), not its first separation's",
       ("    last = before_separation[-1] if before_separation else located[-1]\n", "    last = located[-1]\n")),
    _m("M111", REPORT, "the separation speed read from the velocities before the impulse, not after it",
       ("    separation = max(0.0, -float(last.normal_speed_after))", "    separation = max(0.0, -float(last.normal_speed_before))")),
    # --- the whole case fast (issue 25): the engine's batch-read glue, the pre-impact lone run ------
    _m("M120", WORLD, "the velocity at the impact point with the yaw term turned the wrong way (v - w x r): the approach speeds and the impulse's work",
       ("            out.append((vx + (-ry) * w, vy + rx * w))\n", "            out.append((vx + ry * w, vy - rx * w))\n")),
    _m("M121", PHASE, "the pre-impact lone run moves the CG with the new velocity (semi-implicit), not pymunk's old one",
       ("        qx = x + (vx + 0.0) * dt\n        qy = y + (vy + 0.0) * dt\n",
        "        qx = x + (vx + fx / mass * dt) * dt\n        qy = y + (vy + fy / mass * dt) * dt\n")),
    # --- engaged vehicles: the weld (recon/simulation/weld.py, engine/welds.py; issue 22) ----------
    _m("M180", WELD, "the welded pair's common velocity the plain mean of the two, not their momentum over their mass",
       ("    velocity = (m[:, None] * v).sum(axis=0) / m.sum()\n", "    velocity = v.mean(axis=0)\n")),
    _m("M181", WELD, "the welded body's yaw inertia without Steiner's term (only the two inertias about their own CGs)",
       ("    inertia = float(np.asarray(inertias, dtype=float).sum() + (m * (offsets ** 2).sum(axis=1)).sum())",
        "    inertia = float(np.asarray(inertias, dtype=float).sum())")),
    _m("M182", WELD, "the pair's angular momentum about the common CG without the bodies' own spin (I_i w_i)",
       ("    spin = float((m * (d[:, 0] * u[:, 1] - d[:, 1] * u[:, 0])).sum() + (np.asarray(inertias) * yaw_rates).sum())",
        "    spin = float((m * (d[:, 0] * u[:, 1] - d[:, 1] * u[:, 0])).sum())")),
    _m("M183", WELD, "no pose correction: each CG left where its straight step put it, off the arc of the turning pair",
       ("    placed = centre + frame.offsets @ _rotation(theta).T\n", "    placed = np.asarray(positions, dtype=float)\n")),
    _m("M184", WELD, "the welded offsets turned the wrong way (R(-theta) where R(theta) places them)",
       ("    placed = centre + frame.offsets @ _rotation(theta).T\n", "    placed = centre + frame.offsets @ _rotation(theta)\n")),
    _m("M185", WELDS, "the weld's release test on its impulse, not on its force (impulse over the step)",
       ("            force = math.hypot(*impulses[1]) / dt\n", "            force = math.hypot(*impulses[1])\n")),
    _m("M186", WELDS, "the weld formed at first contact, not at the end of the compression (Eq. 10): less crush",
       ("        return bool(result.finished) or (result.contact and result.crushed_area_a + result.crushed_area_b <= 0.0)",
        "        return True")),
    _m("M187", WORLD, "the weld's impulse left out of the impact record (its impulse and PDOF the compression's alone)",
       ("        impact.impulse = impact.impulse + np.array((jx, jy))\n", "")),
    _m("M188", RESIDUALS, "combined_rest scored at the plain mean of the CGs, not the mass-weighted common CG",
       ("        total, sx, sy = total + mass, sx + mass * x, sy + mass * y\n",
        "        total, sx, sy = total + 1.0, sx + x, sy + y\n")),
    # --- the posterior (recon/analysis/posterior.py) and its scores on staged tests (inverse.py) --------------
    _m("M190", POSTERIOR, "a tolerance read as one standard deviation, not two (the likelihood twice as tight)",
       ("TOLERANCE_SIGMAS = SIGMA_MET\n", "TOLERANCE_SIGMAS = 1.0\n")),
    _m("M191", POSTERIOR, "the Gaussian log-likelihood without its 1/2 (every posterior too narrow by sqrt 2)",
       ("    return -0.5 * total\n", "    return -total\n")),
    _m("M192", POSTERIOR, "a normal prior's log density with the wrong sign (the prior pushes away from its mean)",
       ("            total += -0.5 * ((value - p[0]) / p[1]) ** 2 if p[1] > 0 else 0.0\n",
        "            total += 0.5 * ((value - p[0]) / p[1]) ** 2 if p[1] > 0 else 0.0\n")),
    _m("M193", POSTERIOR, "a residual that cannot be had (no impact) scored as a perfect fit, not likelihood zero",
       ("        if value is None or not math.isfinite(float(value)):\n            return f",
        "        if value is None:\n            return f")),
    _m("M194", INVERSE, "the grid posterior's quantiles off a cumulative that is not normalised to 1",
       ("    cdf /= cdf[-1]\n", "")),
    _m("M195", INVERSE, "a credible interval counted as covering the speed when only its lower end is below it",
       ("        return self.q05 is not None and self.q95 is not None and self.q05 <= self.measured_speed <= self.q95\n",
        "        return self.q05 is not None and self.q95 is not None and self.q05 <= self.measured_speed\n")),
    _m("M196", INVERSE, "the impact-speed error relative to the posterior median, not to the measured speed",
       ("        return 100.0 * (self.median - self.measured_speed) / self.measured_speed\n",
        "        return 100.0 * (self.median - self.measured_speed) / self.median\n")),
    # --- the compiled impact step (issue 25: overlap_kernels.overlap, crush_kernels.crush_step, step_impulse) ---
    _m("M140", KERNELS, "the compiled step impulse's lever arm of B measured from A's CG (W and S of Eqs. 2-4 wrong)",
       ("    r2x, r2y = px - bx, py - by\n", "    r2x, r2y = px - ax, py - ay\n")),
    _m("M141", OVERLAP, "nested outlines (no crossing, one inside the other) certified as apart: no crush at all",
       ("        if _inside(a[0, 0], a[0, 1], b) or _inside(b[0, 0], b[0, 1], a):\n            return NESTED, no_points, no_starts\n",
        "")),
    _m("M142", KERNELS, "the compiled step counts B's part of each overlap polygon as A's (Delta S_2i = Delta S_1i)",
       ("        a2 += s2\n", "        a2 += s1\n")),
    # --- many axles and combinations: statics, the coupling, the hitches (issue 22) ------------------
    _m("M160", STATICS, "the load shared equally among the supports (W / n), not linear in x (equal springs)",
       ("    return tuple(a + b * x for x in xs)\n", "    return tuple(weight / n + 0.0 * (a + b * x) for x in xs)\n")),
    _m("M161", STATICS, "a semitrailer's kingpin load not carried by its tractor (its axles carry only its own weight)",
       ("            weight += load\n", "            weight += 0.0 * load\n")),
    _m("M162", STATICS, "the kingpin load put on the tractor at its CG, not at its coupling point (no moment)",
       ("            moment += load * child.hitch.at[0]  # type: ignore[union-attr]\n", "            moment += 0.0\n")),
    _m("M163", STATICS, "the pitch moment spread with the wrong sign (braking unloads the front axle)",
       ("    return support_loads(xs, 0.0, 1.0)\n", "    return support_loads(xs, 0.0, -1.0)\n")),
    _m("M164", VEHICLE, "twin tires each at the pair's whole load, not half of it (twice the grip)",
       ("                tire = wheels.tire.force(alpha, 0.0, 0.5 * load, mu)\n",
        "                tire = wheels.tire.force(alpha, 0.0, load, mu)\n")),
    _m("M165", VEHICLE, "the roll moment moved off the right wheels onto the left (a left turn loads the inner wheels)",
       ("            ky=tuple(sign * roll / a.track for a, _, _, roll in per_axle for sign in (-1.0, 1.0)),",
        "            ky=tuple(sign * roll / a.track for a, _, _, roll in per_axle for sign in (1.0, -1.0)),")),
    _m("M166", COUPLING, "the pin impulse without the tower's rotation at its pin (the 2x2 compliance's k22 term)",
       ("    k22 = inv + (cbx / ib) * pbx + (cax / ia) * pax\n", "    k22 = inv + (cbx / ib) * pbx\n")),
    _m("M167", COUPLING, "the stop's couple solved with the towed body's inertia alone (too large: it throws the articulation back)",
       ("        return rate / (1.0 / tower[1] + 1.0 / towed[1])\n", "        return rate / (1.0 / towed[1])\n")),
    _m("M168", HITCHES, "the tower's half of the pin impulse applied at its CG, not at the pin (a torque out of nothing)",
       ("                a.apply_impulse_at_world_point((-jx, -jy), point)\n",
        "                a.apply_impulse_at_world_point((-jx, -jy), a.position)\n")),
    _m("M169", HITCHES, "the coupling impulse of an impact step only its last correction round, not their sum",
       ("                c.impulse = (c.impulse[0] + jx, c.impulse[1] + jy)\n", "                c.impulse = (jx, jy)\n")),
    _m("M170", HITCHES, "the coupling force measured without the road's forces on the towed body (m dv alone)",
       ("            jx = body.mass * (body.velocity.x - vx) - (fx + sx) * dt\n",
        "            jx = body.mass * (body.velocity.x - vx)\n"),
       ("            jy = body.mass * (body.velocity.y - vy) - (fy + sy) * dt\n",
        "            jy = body.mass * (body.velocity.y - vy)\n")),
    _m("M171", HITCHES, "a trailer's coupling force without what it passes on to the trailer it tows (a chain)",
       ("            for d in self._towing[c.towed]:  # what it passed on to the vehicles it tows\n",
        "            for d in ():  # what it passed on to the vehicles it tows\n")),
    _m("M172", HITCHES, "the coupling force turned into the tower's axes the wrong way (R(theta), not R(-theta))",
       ("            c.force = ((cos * jx + sin * jy) / dt, (-sin * jx + cos * jy) / dt)\n",
        "            c.force = ((cos * jx - sin * jy) / dt, (sin * jx + cos * jy) / dt)\n")),
    _m("M173", HITCHES, "the coupling breaks only at twice its release_force",
       ("            if release is not None and size >= release * (1.0 - 1e-9):\n",
        "            if release is not None and size >= 2.0 * release:\n")),
    _m("M174", HITCHES, "the articulation stop's correction unbounded (pymunk's default max_bias: it throws the trailer back)",
       ("                stop.max_bias = STOP_MAX_BIAS\n", "                pass\n")),
    _m("M175", HITCHES, "the pin anchored on the towed body at the coupling point's coordinates, not at its kingpin",
       ("            pivot = pymunk.PivotJoint(a, b, tuple(hitch.at), tuple(hitch.kingpin))\n",
        "            pivot = pymunk.PivotJoint(a, b, tuple(hitch.at), tuple(hitch.at))\n")),
    _m("M176", LOADER, "a towed vehicle's velocity at t = 0 without the combination's rotation (omega x r)",
       ("    return (px + rx, py + ry), heading, (vx - w * ry, vy + w * rx), yaw_rate\n",
        "    return (px + rx, py + ry), heading, (vx, vy), yaw_rate\n")),
    _m("M177", LOADER, "articulation_deg turning the towed vehicle left of its tower, not right (the sign)",
       ("    heading = tower_heading - h.articulation_deg\n", "    heading = tower_heading + h.articulation_deg\n")),
    _m("M178", WORLD, "a combination's bodies latched at rest one by one, not as one",
       ("            group = self._group_members[k]\n", "            group = [k]\n")),
    _m("M179", STATICS, "the kingpin no support of a semitrailer's (its axles alone carry it: the CG outside them)",
       ("        on_kingpin = kingpin_supports(v)\n", "        on_kingpin = False\n")),
    # --- the impact's end (recon/simulation/impact/incremental.py) -------------------------------------------
    _m("M112", INC, "Eq. 10 one step late: the second step without new crushed area ends the impact, not the first",
       ("        return ImpactStep(contact=False, finished=True, impulse=np.zeros(2))\n",
        "        state.idle = getattr(state, 'idle', 0) + 1\n"
        "        return ImpactStep(contact=False, finished=state.idle > 1, impulse=np.zeros(2))\n")),
    # the event data recorder (issue 24): M200-M219
    _m("M200", EDR_FILES, "the lateral delta-V taken as SAE J670 prints it (y to the right) into recon's axes (y left)",
       ("            across.append(0.0 - raw * SPEED_UNITS[suffix])", "            across.append(raw * SPEED_UNITS[suffix])")),
    _m("M201", VEHICLE, "a locked wheel's speed sensor reads its contact patch's speed (the CG's) instead of zero",
       ("        out[:, i] = np.where(held | (speed <= 1e-9), 0.0, np.abs(wx))",
        "        out[:, i] = np.where(speed <= 1e-9, 0.0, np.abs(wx))")),
    _m("M202", EDR_RECORDER, "the module's yaw term with the wrong sign: delta omega (r_y, -r_x) for (-r_y, r_x)",
       ("    dvx = at(1, t) - at(1, t0) - dw * ry - rx * dww", "    dvx = at(1, t) - at(1, t0) + dw * ry - rx * dww"),
       ("    dvy = at(2, t) - at(2, t0) + dw * rx - ry * dww", "    dvy = at(2, t) - at(2, t0) - dw * rx - ry * dww")),
    _m("M203", EDR_RECORDER, "the module's centripetal term -omega^2 r left out",
       ("    dvx = at(1, t) - at(1, t0) - dw * ry - rx * dww", "    dvx = at(1, t) - at(1, t0) - dw * ry"),
       ("    dvy = at(2, t) - at(2, t0) + dw * rx - ry * dww", "    dvy = at(2, t) - at(2, t0) + dw * rx")),
    _m("M204", EDR_RECORDER, "the accelerometer's increments turned by the heading at the record's start (fixed axes), not the body's of each instant",
       ("    mid = np.where(s[1:, 5] > 0.0, heading[1:], 0.5 * (heading[1:] + heading[:-1]))",
        "    mid = np.full(len(heading) - 1, heading[0])")),
    _m("M205", EDR_RESIDUALS, "the asynchronous offset applied after the nominal times instead of before them",
       ("        sim_speed, sim_brake, sim_steer = precrash_at(record, base + delta)",
        "        sim_speed, sim_brake, sim_steer = precrash_at(record, base - delta)")),
    _m("M206", VEHICLE, "the service brake read from the wheels' own braking alone, not the driver's",
       ("    per_wheel = [np.ones_like(brake_input) if lk else np.maximum(b, brake_input)",
        "    per_wheel = [np.ones_like(brake_input) if lk else np.full_like(brake_input, b)")),
    _m("M207", EDR_RESIDUALS, "the recorder's time zero taken at first contact, whatever time_offset says",
       ("    t0 = t_c + rec.time_offset\n", "    t0 = t_c\n")),
)


@dataclass
class Outcome:
    """What became of one mutant."""

    id: str
    file: str
    bug: str
    status: str  #: killed-by-law | killed-by-snapshot-only | killed-by-timeout | survived | not-applied | crashed
    killer: str = ""  #: the first failing test (node id) and its short reason
    detail: str = ""  #: why not applied / what crashed
    seconds: float = 0.0


def apply(mutant: Mutant, text: str) -> tuple[str | None, str]:
    """``(mutated text, "")``, or ``(None, reason)`` if a snippet is missing or ambiguous."""
    for k, (find, replace) in enumerate(mutant.edits, 1):
        count = text.count(find)
        if count != 1:
            what = "not found" if count == 0 else f"found {count} times"
            first = find.strip().splitlines()[0][:70]
            return None, f"snippet {k} of {len(mutant.edits)} {what} in {mutant.file}: {first!r}"
        text = text.replace(find, replace)
    return text, ""


def copy_tree(dest: Path) -> Path:
    tree = dest / "tree"
    shutil.copytree(ROOT, tree, ignore=IGNORE, symlinks=True)
    return tree


_FAILED = re.compile(r"^(FAILED|ERROR) (\S+)(?: - (.*))?$")


def run_pytest(tree: Path, args: list[str], timeout: float) -> tuple[str, str, float]:
    """Run pytest on the copy: ``("passed" | "failed" | "timeout" | "crashed" | "empty", first failure, seconds)``."""
    cmd = [sys.executable, "-m", "pytest", "-n", "0", "-x", "-q", "-p", "no:cacheprovider", "--tb=no", "-rfE",
           "--hypothesis-seed=0", *args]
    env = dict(os.environ, PYTHONPATH=str(tree), COLUMNS="250")  # COLUMNS: pytest's summary lines uncut
    start = time.monotonic()
    # a session of its own, so that a hung run and the pools it started are stopped together
    proc = subprocess.Popen(cmd, cwd=tree, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return "timeout", f"no result within {timeout:.0f} s", time.monotonic() - start
    seconds = time.monotonic() - start
    failures = [m for m in (_FAILED.match(line) for line in out.splitlines()) if m]
    first = ""
    if failures:
        kind, node, reason = failures[0].groups()
        first = node + (f" ({kind.lower()}: {reason[:90]})" if reason else f" ({kind.lower()})")
    if proc.returncode == 0:
        return "passed", "", seconds
    if proc.returncode == 5:  # no tests collected
        return "empty", "", seconds
    if proc.returncode == 1 and failures:
        return "failed", first, seconds
    tail = " | ".join(out.strip().splitlines()[-3:])
    return "crashed", first or tail[:200], seconds


def law_args(suite: str | list[str]) -> list[str]:
    if isinstance(suite, list):  # --tests: these test files or node ids
        return ["-m", "not snapshot", *suite]
    if suite == "full":
        return ["-m", "not snapshot", "tests"]
    return ["-m", "not snapshot", *LAW_TESTS]


def evaluate(mutant: Mutant, suite: str | list[str], timeout: float, snapshots: bool) -> Outcome:
    outcome = Outcome(mutant.id, mutant.file, mutant.bug, "survived")
    original = (ROOT / mutant.file).read_text(encoding="utf-8") if (ROOT / mutant.file).exists() else None
    if original is None:
        outcome.status, outcome.detail = "not-applied", f"{mutant.file} does not exist"
        return outcome
    mutated, reason = apply(mutant, original)
    if mutated is None:
        outcome.status, outcome.detail = "not-applied", reason
        return outcome
    with tempfile.TemporaryDirectory(prefix=f"recon-{mutant.id}-") as tmp:
        tree = copy_tree(Path(tmp))
        (tree / mutant.file).write_text(mutated, encoding="utf-8")
        result, first, seconds = run_pytest(tree, law_args(suite), timeout)
        outcome.seconds = seconds
        if result == "failed":
            outcome.status, outcome.killer = "killed-by-law", first
        elif result == "timeout":
            outcome.status, outcome.killer = "killed-by-timeout", first
        elif result == "crashed":
            outcome.status, outcome.detail = "crashed", first
        elif snapshots:
            result, first, seconds = run_pytest(tree, ["-m", "snapshot", "tests"], timeout)
            outcome.seconds += seconds
            if result in ("failed", "crashed"):
                outcome.status, outcome.killer = "killed-by-snapshot-only", first
            elif result == "timeout":
                outcome.status, outcome.killer = "killed-by-timeout", "(snapshot tests) " + first
    return outcome


def baseline(suite: str | list[str], timeout: float) -> float:
    """Run the tests on an unmutated copy: they must pass there, with recon imported from the copy."""
    with tempfile.TemporaryDirectory(prefix="recon-baseline-") as tmp:
        tree = copy_tree(Path(tmp))
        probe = subprocess.run([sys.executable, "-c", "import recon; print(recon.__file__)"], cwd=tree,
                               env=dict(os.environ, PYTHONPATH=str(tree)), capture_output=True, text=True)
        where = probe.stdout.strip()
        if not where.startswith(str(tree)):
            sys.exit(f"mutants: the copy's recon is not the one imported ({where or probe.stderr.strip()}); "
                     "is recon installed in a way that overrides PYTHONPATH?")
        result, first, seconds = run_pytest(tree, law_args(suite), timeout)
        if result != "passed":
            sys.exit(f"mutants: the unmutated tree does not pass its law tests ({result}: {first}); fix that first")
        return seconds


def report(outcomes: list[Outcome], stream=sys.stdout) -> dict:
    w = stream.write
    labels = {"killed-by-law": "law", "killed-by-snapshot-only": "SNAPSHOT ONLY", "killed-by-timeout": "timeout",
              "survived": "SURVIVED", "not-applied": "NOT APPLIED", "crashed": "crashed"}
    for o in outcomes:
        what = o.killer or o.detail
        w(f"{o.id}  {labels[o.status]:<13}  {o.seconds:6.1f} s  {o.file}: {o.bug}\n")
        if what:
            w(f"{'':5}  {'':13}  {'':8}  -> {what}\n")
    counts = {s: sum(o.status == s for o in outcomes) for s in labels}
    applied = len(outcomes) - counts["not-applied"]
    score = counts["killed-by-law"] / applied if applied else 0.0
    w(f"\n{len(outcomes)} mutants, {applied} applied: killed by a law test {counts['killed-by-law']}, "
      f"only by a snapshot {counts['killed-by-snapshot-only']}, by timeout {counts['killed-by-timeout']}, "
      f"crashed {counts['crashed']}, survived {counts['survived']}; not applied {counts['not-applied']}\n")
    w(f"score: {counts['killed-by-law']}/{applied} = {100 * score:.1f} % of the applied mutants killed by a law test\n")
    for status in ("survived", "killed-by-snapshot-only", "not-applied", "crashed"):
        ids = [o.id for o in outcomes if o.status == status]
        if ids:
            w(f"{labels[status].lower()}: {', '.join(ids)}\n")
    return {"counts": counts, "applied": applied, "score": score}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--suite", choices=("laws", "full"), default="laws",
                        help="laws: the files of LAW_TESTS (default); full: the whole suite")
    parser.add_argument("--tests", default="",
                        help="comma-separated test files or node ids to run instead of the suite "
                             "(e.g. to see whether one law test kills one mutant)")
    parser.add_argument("--only", default="", help="comma-separated mutant ids")
    parser.add_argument("--jobs", type=int, default=1, help="mutants run at once (default 1: the machine is shared)")
    parser.add_argument("--timeout", type=float, default=0.0,
                        help="[s] per test run; default four times the unmutated run, at least 120 s")
    parser.add_argument("--no-snapshot", action="store_true", help="do not run the snapshot tests on survivors")
    parser.add_argument("--list", action="store_true", help="list the mutants and exit")
    parser.add_argument("--check", action="store_true", help="only check that every snippet applies; exit 1 if not")
    parser.add_argument("--json", help="also write the outcomes to this JSON file")
    args = parser.parse_args(argv)

    ids = {s.strip() for s in args.only.split(",") if s.strip()}
    unknown = ids - {m.id for m in MUTANTS}
    if unknown:
        parser.error(f"--only: unknown mutant ids {', '.join(sorted(unknown))}")
    chosen = [m for m in MUTANTS if not ids or m.id in ids]
    if args.list or args.check:
        bad = 0
        for m in chosen:
            path = ROOT / m.file
            _, reason = apply(m, path.read_text(encoding="utf-8")) if path.exists() else (None, f"{m.file} does not exist")
            bad += bool(reason)
            print(f"{m.id}  {m.file}: {m.bug}" + (f"\n      NOT APPLICABLE: {reason}" if reason else ""))
            if args.list:
                for find, replace in m.edits:
                    print(f"      - {find.strip()}\n      + {replace.strip()}")
        return 1 if args.check and bad else 0

    suite = [t.strip() for t in args.tests.split(",") if t.strip()] or args.suite
    base = baseline(suite, args.timeout or 1800.0)
    timeout = args.timeout or max(120.0, 4.0 * base)
    print(f"unmutated law tests ({args.tests or args.suite}): passed in {base:.1f} s; timeout per run {timeout:.0f} s; "
          f"{len(chosen)} mutants, {args.jobs} at a time", flush=True)
    outcomes: list[Outcome] = []
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = [pool.submit(evaluate, m, suite, timeout, not args.no_snapshot) for m in chosen]
        for m, f in zip(chosen, futures):
            o = f.result()
            outcomes.append(o)
            print(f"  {o.id} {o.status} {o.seconds:.1f} s {o.killer or o.detail}", flush=True)
    print()
    summary = report(outcomes)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps({"suite": suite, "baseline_seconds": base, **summary,
                                               "mutants": [asdict(o) for o in outcomes]}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
