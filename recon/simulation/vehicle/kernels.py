"""The tire phase compiled (numba): every wheel of every vehicle in one call per step.

The same arithmetic as the Python reference -- :func:`recon.simulation.vehicle.model.wheel_forces`,
:func:`recon.simulation.vehicle.model.body_drag`, :func:`recon.simulation.vehicle.model.wheel_loads`, the built-in models of
:mod:`recon.simulation.tires.models` and the force accumulation of :class:`recon.simulation.engine.tires.TireDrive`
in pymunk -- operation for operation and in the same order, so that the two give the same
numbers bit for bit (``tests/test_tire_phase.py`` checks it on every bundled scene). Where the
reference calls ``math.hypot``, this module calls :func:`py_hypot`, CPython's own algorithm
(numba's ``math.hypot`` is the C library's, which differs in the last bit about once in 170).

One place where the two may part: a wheel exactly on the edge of a friction zone. shapely's
``contains_xy`` (the reference) counts the edge as outside; the crossing test here gives either
side (a point on an edge has measure zero in a run, and no bundled scene meets one).

pymunk integrates the bodies; this module only computes the forces that pymunk's own velocity
update then uses. pymunk advances the positions first in its step (``cpBodyUpdatePosition``:
``p + v dt``, ``a + w dt``), and the reference computes the wheel forces inside the velocity
update, at that new pose with the old velocities: so does :func:`tire_phase`, from the state
before the step. It returns each body's force and torque as pymunk would have summed them from
``apply_force_at_local_point`` at every wheel (``cpBodyApplyForceAtWorldPoint``: the world force,
and the torque of the wheel's world point about the CG), to be set with ``pymunk.batch``.

Array layout (float64; names of the columns below):

* ``state[row]``: one row per pymunk body in the space's iteration order, ``pymunk.batch``'s
  ``ANGLE | POSITION | VELOCITY | ANGULAR_VELOCITY``: angle, x, y, vx, vy, w;
* ``vehicles[v]``: per vehicle, columns ``V_*``;
* ``wheels[v, i]``: per wheel in the vehicle's order (``WheelSet.names``), columns ``W_*``; a vehicle
  has ``vehicles[v, V_WHEELS]`` of them (four on two axles, two per axle of ``axles``), and
  ``vehicles[v, V_GENERAL]`` says whether its load transfer is the general one (many axles, a
  combination: ``W_KX``, ``W_KY``) or the two-axle formulas;
* ``inputs[k]``: driver input rows ``[t, steer (rad), brake]`` of every vehicle, one after the
  other (a vehicle's are ``vehicles[v, V_INPUT_START]`` on, ``V_INPUT_COUNT`` of them);
* ``zones[z]``: friction zones in order, columns ``Z_*``, their vertices in ``zone_xy``;
* ``out[row]``: force x, y and torque per body (zero for every body the tires do not drive).

Like the other kernels they are compiled on first use and cached; ``NUMBA_DISABLE_JIT=1`` runs
them as plain Python with the same numbers.
"""

from __future__ import annotations

import math

import numpy as np

from recon.geometry.kernels import jit

__all__ = [
    "py_hypot",
    "builtin_tire_force",
    "tire_phase",
    "vehicle_step_force",
    "lone_run",
    "vehicle_wheel_forces",
    "V_COLUMNS",
    "W_COLUMNS",
    "Z_COLUMNS",
    "MODE_OFF",
    "MODE_ON",
    "MODE_REST",
    "TIRE_COULOMB",
    "TIRE_LINEAR",
    "TIRE_FIALA",
    "TIRE_DUGOFF",
    "TIRE_MAGIC_FORMULA",
]

# -- layout ------------------------------------------------------------------------------------
V_ROW, V_MODE, V_STEER, V_ROLLING, V_DRAG, V_MASS, V_CG_HEIGHT, V_WHEELBASE, V_TRACK_FRONT, V_TRACK_REAR, \
    V_ROLL_FRONT, V_INPUT_STEERS, V_INPUT_START, V_INPUT_COUNT, V_TIRE, V_P0, V_P1, V_P2, V_P3, V_WHEELS, \
    V_GENERAL = range(21)
V_COLUMNS = 21
W_X, W_Y, W_LOAD, W_LOCKED, W_BRAKE, W_STEERED, W_MASS_LONG, W_MASS_LAT, W_DUAL, W_KX, W_KY = range(11)
W_COLUMNS = 11
Z_START, Z_COUNT, Z_MU, Z_X0, Z_Y0, Z_X1, Z_Y1 = range(7)
Z_COLUMNS = 7

#: ``vehicles[v, V_MODE]``: the impact model owns the body (no tire force, the load transfer kept),
#: the tires act, or the vehicle is at rest (no force, no load transfer)
MODE_OFF, MODE_ON, MODE_REST = 0.0, 1.0, 2.0
#: ``vehicles[v, V_TIRE]``: the built-in tire models; their parameters in V_P0.. (see recon.simulation.engine.tires)
TIRE_COULOMB, TIRE_LINEAR, TIRE_FIALA, TIRE_DUGOFF, TIRE_MAGIC_FORMULA = 0.0, 1.0, 2.0, 3.0, 4.0

_HALF_PI = 0.5 * math.pi
_TAN_LIMIT = 0.5 * math.pi - 1e-12
_DBL_MIN = 2.2250738585072014e-308


# -- CPython's math.hypot --------------------------------------------------------------------
@jit
def _split(a: float) -> tuple[float, float]:
    """Veltkamp's split of a double into two halves of 26 bits."""
    t = 134217729.0 * a
    hi = t - (t - a)
    return hi, a - hi


@jit
def _two_product(a: float, b: float) -> tuple[float, float]:
    """``(fl(a b), its exact rounding error)`` (Dekker), what CPython's ``dl_mul`` gives with fma."""
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, al * bl - (((p - ah * bh) - al * bh) - ah * bl)


@jit
def py_hypot(x: float, y: float) -> float:
    """``math.hypot(x, y)`` as CPython (3.8 and later) computes it: ``vector_norm`` in
    Modules/mathmodule.c -- lossless power-of-two scaling, exact squares, compensated summation and
    a differential correction of the square root -- so that the compiled tire phase gives the
    Python reference's numbers to the last bit (``tests/test_tire_phase.py`` compares them)."""
    x = abs(x)
    y = abs(y)
    mx = 0.0
    if x > mx:
        mx = x
    if y > mx:
        mx = y
    if math.isinf(mx):
        return mx
    if math.isnan(x) or math.isnan(y):
        return math.nan
    if mx == 0.0:
        return mx
    e = math.frexp(mx)[1]
    unscale = 1.0
    if e < -1023:  # subnormal: to normal numbers first, as CPython does
        x /= _DBL_MIN
        y /= _DBL_MIN
        e = math.frexp(mx / _DBL_MIN)[1]
        unscale = _DBL_MIN
    scale = math.ldexp(1.0, -e)
    csum = 1.0
    frac1 = 0.0
    frac2 = 0.0
    for v in (x * scale, y * scale):
        hi, lo = _two_product(v, v)
        s = csum + hi
        frac2 += (csum - s) + hi
        csum = s
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _two_product(-h, h)
    s = csum + hi
    frac2 += (csum - s) + hi
    csum = s
    frac1 += lo
    d = csum - 1.0 + (frac1 + frac2)
    h += d / (2.0 * h)
    return unscale * (h / scale)


# -- Python's min and max, exactly -------------------------------------------------------------
@jit
def _max(a: float, b: float) -> float:
    """Python's ``max(a, b)``: ``a`` unless ``b > a``."""
    return b if b > a else a


@jit
def _min(a: float, b: float) -> float:
    """Python's ``min(a, b)``: ``a`` unless ``b < a``."""
    return b if b < a else a


# -- the built-in tire models (recon/simulation/tires/models.py) ------------------------------------------
@jit
def _slip_terms(slip_angle: float, slip_ratio: float) -> tuple[float, float, float]:
    kappa = _min(_max(slip_ratio, -1.0), 1.0)
    alpha = _min(_max(slip_angle, -_HALF_PI), _HALF_PI)
    sy = math.tan(alpha) if abs(alpha) < _TAN_LIMIT else math.copysign(1e12, alpha)
    return -kappa, sy, 1.0 + kappa


@jit
def _against(fx_dir: float, fy_dir: float, magnitude: float) -> tuple[float, float]:
    norm = py_hypot(fx_dir, fy_dir)
    if norm <= 0.0:
        return 0.0, 0.0
    return -magnitude * fx_dir / norm, -magnitude * fy_dir / norm


@jit
def _stiffnesses(p: np.ndarray, load: float) -> tuple[float, float]:
    """``(C_x, C_alpha)``; ``p`` = cornering_coefficient, longitudinal_coefficient,
    cornering_stiffness, longitudinal_stiffness."""
    cx = p[3] if p[3] > 0.0 else p[1] * load
    ca = p[2] if p[2] > 0.0 else p[0] * load
    return cx, ca


@jit
def builtin_tire_force(model: float, p: np.ndarray, slip_angle: float, slip_ratio: float, normal_load: float,
                       mu: float) -> tuple[float, float]:
    """``(longitudinal, lateral)`` [N] of a built-in tire model (``TIRE_*``) with parameters ``p``,
    as its ``force`` method in :mod:`recon.simulation.tires.models` gives them."""
    if model == TIRE_COULOMB:
        sx, sy, _ = _slip_terms(slip_angle, slip_ratio)
        return _against(sx, sy, mu * normal_load)
    if model == TIRE_LINEAR:
        sx, sy, _ = _slip_terms(slip_angle, slip_ratio)
        cx, ca = _stiffnesses(p, normal_load)
        fx, fy = cx * sx, ca * sy
        magnitude = py_hypot(fx, fy)
        limit = mu * normal_load
        if magnitude <= limit:
            return -fx, -fy
        scale = limit / magnitude
        return -fx * scale, -fy * scale
    if model == TIRE_FIALA:
        sx, sy, rolling = _slip_terms(slip_angle, slip_ratio)
        cx, ca = _stiffnesses(p, normal_load)
        if rolling <= 1e-9:
            return _against(sx, sy, mu * normal_load)
        fx, fy = cx * sx / rolling, ca * sy / rolling
        limit = mu * normal_load
        if limit <= 0.0:
            return 0.0, 0.0
        z = py_hypot(fx, fy) / (3.0 * limit)
        magnitude = limit if z >= 1.0 else limit * (3.0 * z - 3.0 * z * z + z * z * z)
        return _against(fx, fy, magnitude)
    if model == TIRE_DUGOFF:
        s, tan_a, rolling = _slip_terms(slip_angle, slip_ratio)
        cx, ca = _stiffnesses(p, normal_load)
        fx, fy = cx * s, ca * tan_a
        r = py_hypot(fx, fy)
        limit = mu * normal_load
        if r <= 0.0 or limit <= 0.0:
            return 0.0, 0.0
        lam = limit * rolling / (2.0 * r)
        if lam < 1.0:
            scale = (2.0 - lam) * limit / (2.0 * r)
        else:
            scale = 1.0 / rolling
        return -fx * scale, -fy * scale
    # TIRE_MAGIC_FORMULA: p = B, C, E
    sx = -_min(_max(slip_ratio, -1.0), 1.0)
    sy = _min(_max(slip_angle, -_HALF_PI), _HALF_PI)
    x = py_hypot(sx, sy)
    if x == 0.0:
        return 0.0, 0.0
    bx = p[0] * x
    shape = math.sin(p[1] * math.atan(bx - p[2] * (bx - math.atan(bx))))
    return _against(sx, sy, mu * normal_load * abs(shape))


# -- the four-wheel model (recon/simulation/vehicle/model.py) ---------------------------------------------------
@jit
def _clamp(force: float, velocity: float, mass: float, dt: float) -> float:
    limit = mass * abs(velocity) / dt
    return _max(-limit, _min(limit, force))


@jit
def _driver(vehicle: np.ndarray, inputs: np.ndarray, t: float) -> tuple[float, float]:
    """``WheelSet.driver``: (steer [rad], brake fraction) at time ``t``."""
    n = int(vehicle[V_INPUT_COUNT])
    if n == 0:
        return vehicle[V_STEER], 0.0
    k0 = int(vehicle[V_INPUT_START])
    if t <= inputs[k0, 0]:
        steer, brake = inputs[k0, 1], inputs[k0, 2]
    elif t >= inputs[k0 + n - 1, 0]:
        steer, brake = inputs[k0 + n - 1, 1], inputs[k0 + n - 1, 2]
    else:
        k = 0
        while k + 1 < n and inputs[k0 + k + 1, 0] <= t:  # bisect_right - 1
            k += 1
        a, b = k0 + k, k0 + k + 1
        f = (t - inputs[a, 0]) / (inputs[b, 0] - inputs[a, 0])
        steer = inputs[a, 1] + f * (inputs[b, 1] - inputs[a, 1])
        brake = inputs[a, 2] + f * (inputs[b, 2] - inputs[a, 2])
    return (steer if vehicle[V_INPUT_STEERS] != 0.0 else vehicle[V_STEER]), brake


@jit
def _inside(zone_xy: np.ndarray, start: int, count: int, x: float, y: float) -> bool:
    """Whether (x, y) lies inside a zone's polygon (even-odd crossings of a ray to +x)."""
    inside = False
    j = start + count - 1
    for i in range(start, start + count):
        xi, yi = zone_xy[i, 0], zone_xy[i, 1]
        xj, yj = zone_xy[j, 0], zone_xy[j, 1]
        if (yi > y) != (yj > y) and x < (xj - xi) * (y - yi) / (yj - yi) + xi:
            inside = not inside
        j = i
    return inside


@jit
def _mu_at(zones: np.ndarray, zone_xy: np.ndarray, road_mu: float, x: float, y: float) -> float:
    """``RoadFriction(x, y)``: the mu of the first zone containing the point, else the road's."""
    for z in range(zones.shape[0]):
        if zones[z, Z_X0] <= x <= zones[z, Z_X1] and zones[z, Z_Y0] <= y <= zones[z, Z_Y1] \
                and _inside(zone_xy, int(zones[z, Z_START]), int(zones[z, Z_COUNT]), x, y):
            return zones[z, Z_MU]
    return road_mu


@jit
def vehicle_wheel_forces(vehicle: np.ndarray, wheels: np.ndarray, inputs: np.ndarray, zones: np.ndarray,
                         zone_xy: np.ndarray, road_mu: float, angle: float, x: float, y: float, vx: float,
                         vy: float, yaw_rate: float, t: float, dt: float, accel_x: float, accel_y: float,
                         out: np.ndarray) -> None:
    """:func:`recon.simulation.vehicle.model.wheel_forces` for one vehicle: the body-axes force of each wheel into
    ``out[i, 0:2]`` (the vehicle's wheel order)."""
    c, s = math.cos(angle), math.sin(angle)
    vbx, vby = c * vx + s * vy, -s * vx + c * vy
    steer, brake_input = _driver(vehicle, inputs, t)
    cos_d, sin_d = math.cos(steer), math.sin(steer)
    # wheel_loads: the quasi-static load transfer of the last step's CG acceleration
    general = vehicle[V_GENERAL] != 0.0
    transfer = not (vehicle[V_CG_HEIGHT] <= 0.0 or (accel_x == 0.0 and accel_y == 0.0))
    load_fl, load_fr, load_rl, load_rr = 0.0, 0.0, 0.0, 0.0
    mh = 0.0
    if transfer:
        mh = vehicle[V_MASS] * vehicle[V_CG_HEIGHT]
    if not general:
        load_fl, load_fr = wheels[0, W_LOAD], wheels[1, W_LOAD]
        load_rl, load_rr = wheels[2, W_LOAD], wheels[3, W_LOAD]
        if transfer:
            axle = -0.5 * mh * accel_x / vehicle[V_WHEELBASE]
            front = vehicle[V_ROLL_FRONT] * mh * accel_y / vehicle[V_TRACK_FRONT]
            rear = (1.0 - vehicle[V_ROLL_FRONT]) * mh * accel_y / vehicle[V_TRACK_REAR]
            load_fl, load_fr = _max(load_fl + axle - front, 0.0), _max(load_fr + axle + front, 0.0)
            load_rl, load_rr = _max(load_rl - axle - rear, 0.0), _max(load_rr - axle + rear, 0.0)
    tire = vehicle[V_TIRE]
    params = vehicle[V_P0:V_P3 + 1]
    rolling = vehicle[V_ROLLING]
    for i in range(int(vehicle[V_WHEELS])):
        px, py = wheels[i, W_X], wheels[i, W_Y]
        ux, uy = vbx - yaw_rate * py, vby + yaw_rate * px  # contact-patch velocity, body axes
        if wheels[i, W_STEERED] != 0.0:
            cd, sd = cos_d, sin_d
        else:
            cd, sd = 1.0, 0.0
        wx, wy = cd * ux + sd * uy, -sd * ux + cd * uy  # wheel frame
        speed = py_hypot(wx, wy)
        if speed <= 1e-9:
            out[i, 0] = 0.0
            out[i, 1] = 0.0
            continue
        if general:
            load = wheels[i, W_LOAD]
            if transfer:
                load = _max(load + mh * (accel_x * wheels[i, W_KX] + accel_y * wheels[i, W_KY]), 0.0)
        else:
            load = load_fl if i == 0 else (load_fr if i == 1 else (load_rl if i == 2 else load_rr))
        if zones.shape[0] == 0:
            mu = road_mu
        else:
            mu = _mu_at(zones, zone_xy, road_mu, x + c * px - s * py, y + s * px + c * py)
        limit = mu * load
        brake = _max(wheels[i, W_BRAKE], brake_input)
        mass_long, mass_lat = wheels[i, W_MASS_LONG], wheels[i, W_MASS_LAT]
        # brake_holds(brake, wx, speed): the brake holds the wheel locked
        if wheels[i, W_LOCKED] != 0.0 or brake >= 1.0 or (brake > 0.0 and abs(wx) <= brake * speed):
            fx, fy = -limit * wx / speed, -limit * wy / speed
        else:
            alpha = math.atan2(wy, abs(wx))
            if wheels[i, W_DUAL] != 0.0:  # twin tires: two at the pair's centre, each with half the load
                longitudinal, fy = builtin_tire_force(tire, params, alpha, 0.0, 0.5 * load, mu)
                longitudinal, fy = 2.0 * longitudinal, 2.0 * fy
            else:
                longitudinal, fy = builtin_tire_force(tire, params, alpha, 0.0, load, mu)
            direction = 1.0 if wx >= 0.0 else -1.0
            fx = direction * longitudinal
            fx -= direction * (brake * limit + rolling * load)
            fx = _clamp(fx, wx, mass_long, dt)
            if abs(fx) > limit:
                fx = math.copysign(limit, fx)
            room = math.sqrt(_max(limit * limit - fx * fx, 0.0))
            if abs(fy) > room:
                fy = math.copysign(room, fy)
        fx = _clamp(fx, wx, mass_long, dt)
        fy = _clamp(fy, wy, mass_lat, dt)
        out[i, 0] = cd * fx - sd * fy
        out[i, 1] = sd * fx + cd * fy


@jit
def vehicle_step_force(vehicle: np.ndarray, wheels: np.ndarray, inputs: np.ndarray, zones: np.ndarray,
                       zone_xy: np.ndarray, road_mu: float, t: float, dt: float, a0: float, x0: float, y0: float,
                       vx: float, vy: float, w: float, accel: np.ndarray, forces: np.ndarray,
                       ) -> tuple[float, float, float]:
    """One vehicle's ``(fx, fy, torque)`` for the step of ``dt`` [s] from the state ``a0, x0, y0,
    vx, vy, w`` (angle, position, velocity, yaw rate): the forces at the pose pymunk's position
    update will give it, summed as pymunk sums them; ``accel`` (2,) becomes the CG acceleration
    (body axes) of the next step's load transfer, ``forces`` (wheels, 2) the wheels' body-axes forces
    (``vehicle[V_WHEELS]`` of them)."""
    # cpBodyUpdatePosition (v_bias and w_bias are zero: pymunk resolves no contact)
    x = x0 + (vx + 0.0) * dt
    y = y0 + (vy + 0.0) * dt
    angle = a0 + (w + 0.0) * dt
    vehicle_wheel_forces(vehicle, wheels, inputs, zones, zone_xy, road_mu, angle, x, y, vx, vy, w, t, dt,
                         accel[0], accel[1], forces)
    # the body's transform (cpBody's SetTransform with the CG at the origin) and
    # cpBodyApplyForceAtLocalPoint at each wheel, in order
    ta, tb = math.cos(angle), math.sin(angle)
    tc, td = -tb, ta
    tx, ty = x - (0.0 * ta - 0.0 * tb), y - (0.0 * tb + 0.0 * ta)
    cog_x, cog_y = ta * 0.0 + tc * 0.0 + tx, tb * 0.0 + td * 0.0 + ty
    fx_sum, fy_sum, torque = 0.0, 0.0, 0.0
    n = int(vehicle[V_WHEELS])
    for i in range(n):
        bfx, bfy = forces[i, 0], forces[i, 1]
        px, py = wheels[i, W_X], wheels[i, W_Y]
        gfx, gfy = ta * bfx + tc * bfy, tb * bfx + td * bfy
        gpx, gpy = ta * px + tc * py + tx, tb * px + td * py + ty
        fx_sum += gfx
        fy_sum += gfy
        rx, ry = gpx - cog_x, gpy - cog_y
        torque += rx * gfy - ry * gfx
    drag_x, drag_y = 0.0, 0.0
    if vehicle[V_DRAG] > 0.0:  # body_drag, applied at the CG (no torque)
        speed = py_hypot(vx, vy)
        if speed > 0.0:
            mass = vehicle[V_MASS]
            magnitude = _min(mass * vehicle[V_DRAG], mass * speed / dt)
            drag_x, drag_y = -magnitude * vx / speed, -magnitude * vy / speed
        fx_sum += drag_x
        fy_sum += drag_y
        torque += 0.0 * drag_y - 0.0 * drag_x
    if vehicle[V_CG_HEIGHT] > 0.0:  # the CG acceleration from the road forces (body axes)
        bx = 0.0
        by = 0.0
        for i in range(n):
            bx += forces[i, 0]
            by += forces[i, 1]
        if vehicle[V_DRAG] > 0.0:
            bx, by = bx + ta * drag_x + tb * drag_y, by - tb * drag_x + ta * drag_y
        accel[0] = bx / vehicle[V_MASS]
        accel[1] = by / vehicle[V_MASS]
    return fx_sum, fy_sum, torque


@jit
def tire_phase(state: np.ndarray, vehicles: np.ndarray, wheels: np.ndarray, inputs: np.ndarray,
               zones: np.ndarray, zone_xy: np.ndarray, road_mu: float, t: float, dt: float,
               accel: np.ndarray, out: np.ndarray) -> int:
    """One step's tire forces of every vehicle: ``out[row] = (fx, fy, torque)`` as pymunk sums
    them, ``accel[v]`` the new CG acceleration (body axes) for the next step's load transfer.

    ``state`` is every body before the step; the forces are those at the pose pymunk's position
    update will give it (the reference computes them there, see the module docstring). Returns
    the number of vehicles whose tires acted.
    """
    out[:, :] = 0.0
    forces = np.empty((wheels.shape[1], 2))
    acting = 0
    for v in range(vehicles.shape[0]):
        vehicle = vehicles[v]
        mode = vehicle[V_MODE]
        if mode == MODE_REST:  # TireDrive: a vehicle at rest has no load transfer
            accel[v, 0] = 0.0
            accel[v, 1] = 0.0
            continue
        if mode != MODE_ON:
            continue
        acting += 1
        r = int(vehicle[V_ROW])
        fx, fy, torque = vehicle_step_force(vehicle, wheels[v], inputs, zones, zone_xy, road_mu, t, dt, state[r, 0],
                                            state[r, 1], state[r, 2], state[r, 3], state[r, 4], state[r, 5],
                                            accel[v], forces)
        out[r, 0] = fx
        out[r, 1] = fy
        out[r, 2] = torque
    return acting


@jit
def lone_run(vehicle: np.ndarray, wheels: np.ndarray, inputs: np.ndarray, zones: np.ndarray, zone_xy: np.ndarray,
             road_mu: float, mass: float, moment: float, times: np.ndarray, states: np.ndarray) -> float:
    """One vehicle alone on the road, its tires acting, stepped through ``times`` [s] as pymunk
    steps a lone body (:class:`recon.simulation.engine.solo.LoneVehicle`): the forces of
    :func:`vehicle_step_force`, then ``cpBodyUpdatePosition`` and ``cpBodyUpdateVelocity`` with
    no gravity and no damping (``v + (0 + f m_inv) dt``, ``w + t i_inv dt``, with ``m_inv = 1 / m``
    and ``i_inv = 1 / i`` as chipmunk keeps them). The pre-impact phase's shooting runs it.

    ``states[0]`` is the start state ``(x, y, heading, vx, vy, yaw_rate)`` at ``times[0]``; row k
    becomes the state at ``times[k]``. Returns the CG path [m], the sum of the steps' chords
    (``math.hypot`` as CPython computes it).
    """
    m_inv = 1.0 / mass
    i_inv = 1.0 / moment
    x, y, a = states[0, 0], states[0, 1], states[0, 2]
    vx, vy, w = states[0, 3], states[0, 4], states[0, 5]
    accel = np.zeros(2)
    forces = np.empty((wheels.shape[0], 2))
    path = 0.0
    for k in range(times.shape[0] - 1):
        t = times[k]
        dt = times[k + 1] - t
        fx, fy, torque = vehicle_step_force(vehicle, wheels, inputs, zones, zone_xy, road_mu, t, dt, a, x, y, vx, vy,
                                            w, accel, forces)
        qx = x + (vx + 0.0) * dt
        qy = y + (vy + 0.0) * dt
        a = a + (w + 0.0) * dt
        vx = vx * 1.0 + (0.0 + fx * m_inv) * dt
        vy = vy * 1.0 + (0.0 + fy * m_inv) * dt
        w = w * 1.0 + torque * i_inv * dt
        path += py_hypot(qx - x, qy - y)
        x, y = qx, qy
        states[k + 1, 0] = x
        states[k + 1, 1] = y
        states[k + 1, 2] = a
        states[k + 1, 3] = vx
        states[k + 1, 4] = vy
        states[k + 1, 5] = w
    return path


# -- the engine's bookkeeping after a step -----------------------------------------------------
@jit
def all_finite(state: np.ndarray) -> bool:
    """Whether every number of the bodies' state is finite."""
    for r in range(state.shape[0]):
        for c in range(state.shape[1]):
            if not math.isfinite(state[r, c]):
                return False
    return True


@jit
def rest_candidates(state: np.ndarray, rows: np.ndarray, at_rest: np.ndarray, rest_speed: float,
                    rest_yaw_rate: float, out: np.ndarray) -> int:
    """Vehicles not at rest whose speed (``sqrt(vx**2 + vy**2)``, as pymunk's ``Vec2d.length``)
    is below ``rest_speed`` and whose yaw rate is below ``rest_yaw_rate``: their slots into
    ``out``, their number returned."""
    n = 0
    for k in range(rows.shape[0]):
        if at_rest[k]:
            continue
        r = rows[k]
        vx, vy, w = state[r, 3], state[r, 4], state[r, 5]
        if math.sqrt(vx * vx + vy * vy) < rest_speed and abs(w) < rest_yaw_rate:
            out[n] = k
            n += 1
    return n
