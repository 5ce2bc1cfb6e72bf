"""Estimates for keys a scene may leave out, and warnings for inputs that are valid but implausible.

Yaw inertia
    :func:`estimate_yaw_inertia` is the yaw moment of inertia of a uniform plate of the vehicle's
    mass spread over its plan-view outline, about the CG (the origin of the body axes):
    ``I = m / A * integral (x^2 + y^2) dA`` by the polygon second-moment formula. For a
    rectangle of length L and width W centred on the CG this is the closed form m (L^2 + W^2) / 12;
    a CG off the centre (``cg_to_front``, an outline or mesh) adds m d^2 (parallel axes).

    This is *not* a published regression. The regressions usually quoted for passenger cars
    (Garrott, Monk and Chrstos, SAE 881767, fits of NHTSA's measured inertias against weight;
    MacInnis, Cliff and Ising, SAE 970951, a comparison of estimation techniques) could not be
    checked here: their coefficients were not available to verify, and recon does not print
    numbers it cannot cite. The plate is exact physics for a uniform body and is the reference
    that the plausibility check below uses. On the paper's Table 1 it gives 5212 kg m^2 for
    vehicle 1 (Table 1: 4704, 11 % high) and 1730 kg m^2 for vehicle 2 (Table 1: 2263, 24 % low).
    A vehicle whose yaw inertia is estimated carries ``"yaw_inertia"`` in
    :attr:`VehicleSpec.estimated <recon.scene.model.VehicleSpec.estimated>`; give the measured
    value whenever it is known.

Implausible inputs (issue 11), one line each, never fatal (:func:`vehicle_warnings`):
    a vehicle with wheels lighter than :data:`MIN_WHEELED_MASS`; a speed above :data:`MAX_PLAUSIBLE_SPEED`;
    a yaw inertia more than :data:`INERTIA_FACTOR` times away from the plate's; a stiffness outside
    :data:`STIFFNESS_RANGE` (the paper uses 350 kN/m^2 for both cars); a length, width, wheelbase
    or yaw inertia out of proportion to the mass (issue 21: ``length = 15.7``, feet typed as
    metres, on a 1500 kg car), below.

Sizes against the mass
    Vehicles of one build are roughly alike in shape, so each size grows as the cube root of the
    mass: ``size = c m^(1/3)``. The ranges of c are those of measured vehicles, computed here
    from the published data, and a size warns when it lies more than :data:`SIZE_FACTOR` (2)
    times outside them (a unit typed wrongly is a factor of 3.28 for feet, 39.4 for inches):

    * length, width and wheelbase: the 93 cars of Lock's *1993 New Car Data* (R. H. Lock,
      Journal of Statistics Education 1(1), 1993; R's ``MASS::Cars93``, inches and pounds):
      768-1862 kg, 3.58-5.56 m long, 1.52-1.98 m wide, wheelbases 2.29-3.02 m, so c in
      :data:`LENGTH_PER_CUBE_ROOT_MASS`, :data:`WIDTH_PER_CUBE_ROOT_MASS`,
      :data:`WHEELBASE_PER_CUBE_ROOT_MASS` [m kg^-1/3];
    * yaw inertia, as its radius of gyration ``k = sqrt(I / m)``: the 204 vehicles without
      ballast of NHTSA's Light Vehicle Inertial Parameter Database (Heydinger et al., "Measured
      vehicle inertial parameters - NHTSA's data through November 1998", SAE 1999-01-1336), read
      from K. Tse's replot of it (kktse.github.io, 2020; his fit I = 2.961 m - 1596 is
      reproduced from those points): 815-2667 kg, cars, vans, pickups and SUVs, k from 1.04 m
      (1988 Suzuki Samurai) to 1.74 m (1984 GMC C-20 Suburban), c in
      :data:`GYRATION_PER_CUBE_ROOT_MASS`.

    The scaling carries the car ranges to heavy vehicles, and the legal maxima of Directive
    96/53/EC (Annex I: a motor vehicle 12.00 m, an articulated vehicle 16.50 m at 40 t) sit
    inside them (0.46 and 0.48 m kg^-1/3). Width does not scale: heavy vehicles are held to the
    legal maximum (Directive 96/53/EC 2.55 m, 2.60 m for conditioned bodies; 23 CFR 658.15, 102
    in or 2.6 m) whatever their mass, so a width only warns above :data:`MAX_ROAD_WIDTH` or
    above the cars' range, never below (a 44 t truck is 0.072 m kg^-1/3 wide). A yaw inertia
    that recon estimated is not checked against the mass (its length and width are).
"""

from __future__ import annotations

import math
from collections.abc import Collection, Sequence

__all__ = ["estimate_yaw_inertia", "plate_yaw_inertia", "vehicle_warnings", "size_warnings", "MIN_WHEELED_MASS",
           "MAX_PLAUSIBLE_SPEED", "INERTIA_FACTOR", "STIFFNESS_RANGE", "LENGTH_PER_CUBE_ROOT_MASS",
           "WIDTH_PER_CUBE_ROOT_MASS", "WHEELBASE_PER_CUBE_ROOT_MASS", "GYRATION_PER_CUBE_ROOT_MASS",
           "SIZE_FACTOR", "MAX_ROAD_WIDTH"]

MIN_WHEELED_MASS = 400.0  #: [kg] lighter vehicles with four wheels are unusual (a unit mistake?)
MAX_PLAUSIBLE_SPEED = 70.0  #: [m/s] 252 km/h
INERTIA_FACTOR = 3.0  #: a given yaw inertia this many times above or below the plate's warns
STIFFNESS_RANGE = (5e4, 5e6)  #: [N/m^2] usual crush stiffness of cars
#: [m kg^-1/3] length / mass^(1/3) of the 93 cars of Cars93 (Lock 1993): min and max
LENGTH_PER_CUBE_ROOT_MASS = (0.3725, 0.4540)
#: [m kg^-1/3] width / mass^(1/3), the same cars
WIDTH_PER_CUBE_ROOT_MASS = (0.1477, 0.1747)
#: [m kg^-1/3] wheelbase / mass^(1/3), the same cars
WHEELBASE_PER_CUBE_ROOT_MASS = (0.2054, 0.2579)
#: [m kg^-1/3] yaw radius of gyration sqrt(I/m) / mass^(1/3) of NHTSA's 204 light vehicles (SAE 1999-01-1336)
GYRATION_PER_CUBE_ROOT_MASS = (0.0969, 0.1379)
#: a size this many times outside the measured range warns
SIZE_FACTOR = 2.0
#: [m] the widest road vehicle without a permit: EU 2.55 m (2.60 conditioned), US 102 in (2.6 m)
MAX_ROAD_WIDTH = 2.6
#: [m] one foot, for the hint that a size was written in feet
FOOT = 0.3048

Point = tuple[float, float]


def plate_yaw_inertia(mass: float, outline: Sequence[Point]) -> float:
    """[kg m^2] Yaw inertia about the origin of a uniform plate of ``mass`` over a simple polygon.

    ``I = m / A * (1/12) * sum (x_i y_{i+1} - x_{i+1} y_i) (x_i^2 + x_i x_{i+1} + x_{i+1}^2
    + y_i^2 + y_i y_{i+1} + y_{i+1}^2)`` with the shoelace area ``A`` (either orientation).

    >>> plate_yaw_inertia(1200.0, ((2.0, -0.9), (2.0, 0.9), (-2.0, 0.9), (-2.0, -0.9)))  # m (L^2 + W^2) / 12
    1924.0
    """
    area = 0.0
    second = 0.0
    n = len(outline)
    for i in range(n):
        x0, y0 = outline[i]
        x1, y1 = outline[(i + 1) % n]
        cross = x0 * y1 - x1 * y0
        area += cross
        second += cross * (x0 * x0 + x0 * x1 + x1 * x1 + y0 * y0 + y0 * y1 + y1 * y1)
    area *= 0.5
    return mass * (second / 12.0) / area


def estimate_yaw_inertia(mass: float, outline: Sequence[Point]) -> float:
    """[kg m^2] The yaw inertia recon uses when a scene gives none: the plate of :func:`plate_yaw_inertia`."""
    return plate_yaw_inertia(mass, outline)


def _band(mass: float, per_cube_root: tuple[float, float]) -> tuple[float, float]:
    """[m] the plausible span of a size for ``mass``: the measured range, SIZE_FACTOR wider each way."""
    root = mass ** (1.0 / 3.0)
    return per_cube_root[0] * root / SIZE_FACTOR, per_cube_root[1] * root * SIZE_FACTOR


def _size_text(what: str, value: float, mass: float, lo: float, hi: float, source: str) -> str:
    feet = value * FOOT
    hint = f"; written in feet? {value:g} ft is {feet:.2f} m" if value > hi and lo <= feet <= hi else ""
    return (f"{value:g} m is implausible for a vehicle of {mass:g} kg: its {what} would be {lo:.2f} .. {hi:.2f} m "
            f"(twice the range of {source}, scaled by mass^(1/3)){hint}")


def size_warnings(mass: float, length: float, width: float, wheelbase: float | None = None,
                  yaw_inertia: float | None = None) -> dict[str, str]:
    """``{key: reason}`` for each size out of proportion to ``mass`` (see the module doc).

    >>> sorted(size_warnings(1500.0, 15.7, 1.8))
    ['length']
    >>> size_warnings(1500.0, 4.6, 1.8, 2.7, 2500.0), size_warnings(40000.0, 16.5, 2.55, 3.8, 40000.0 * 3.8 ** 2)
    ({}, {})
    """
    cars = "the 93 cars of Lock's 1993 New Car Data"
    out = {}
    lo, hi = _band(mass, LENGTH_PER_CUBE_ROOT_MASS)
    if not lo <= length <= hi:
        out["length"] = _size_text("length", length, mass, lo, hi, cars)
    _, hi = _band(mass, WIDTH_PER_CUBE_ROOT_MASS)
    if width > min(hi, MAX_ROAD_WIDTH):
        out["width"] = (f"{width:g} m is implausible for a vehicle of {mass:g} kg: wider than "
                        + (f"a road vehicle may be without a permit ({MAX_ROAD_WIDTH:g} m: EU 2.55 m, US 102 in)"
                           if hi > MAX_ROAD_WIDTH else f"{hi:.2f} m (twice the range of {cars}, scaled by mass^(1/3))")
                        + (f"; written in feet? {width:g} ft is {width * FOOT:.2f} m" if width * FOOT <= min(hi, MAX_ROAD_WIDTH) else ""))
    if wheelbase is not None:
        lo, hi = _band(mass, WHEELBASE_PER_CUBE_ROOT_MASS)
        if not lo <= wheelbase <= hi:
            out["wheelbase"] = _size_text("wheelbase", wheelbase, mass, lo, hi, cars)
    if yaw_inertia is not None:
        lo, hi = _band(mass, GYRATION_PER_CUBE_ROOT_MASS)
        k = math.sqrt(yaw_inertia / mass)
        if not lo <= k <= hi:
            out["yaw_inertia"] = (f"{yaw_inertia:g} kg m^2 is implausible for a vehicle of {mass:g} kg: its radius of "
                                  f"gyration sqrt(I/m) = {k:.2f} m would be {lo:.2f} .. {hi:.2f} m, {mass * lo * lo:.0f} "
                                  f".. {mass * hi * hi:.0f} kg m^2 (twice the range of NHTSA's 204 measured light "
                                  f"vehicles, SAE 1999-01-1336, scaled by mass^(1/3)); check the unit")
    return out


def vehicle_warnings(vehicle, name: str, given: Collection[str], earlier: Sequence[str] = ()) -> list[str]:  # type: ignore[no-untyped-def]
    """The implausible-input warnings of one resolved vehicle (``name`` is ``vehicles[0]``).

    ``given`` lists the keys the scene wrote for it; ``earlier`` holds warnings already made (a
    key that already has one, such as a speed read in m/s that looks like km/h, gets no second).
    """
    out: list[str] = []

    def warn(key: str, text: str) -> None:
        field = f"{name}.{key}"
        if not any(w.startswith(field + ":") for w in earlier):
            out.append(f"{field}: {text}")

    if vehicle.chassis is not None and vehicle.mass < MIN_WHEELED_MASS:
        warn("mass", f"{vehicle.mass:g} kg is light for a vehicle with wheels (under {MIN_WHEELED_MASS:g} kg); "
                     "check the unit")
    speed = math.hypot(*vehicle.velocity)
    if speed > MAX_PLAUSIBLE_SPEED:
        key = "speed" if "speed" in given else "velocity"
        warn(key, f"{speed:g} m/s ({speed * 3.6:.0f} km/h) is above {MAX_PLAUSIBLE_SPEED:g} m/s")
    # the wheelbase ranges are cars': not for axles = [...] (trucks, trailers, whose first-to-last axle span
    # is no car's wheelbase) nor for a towed vehicle
    two_axle = vehicle.chassis is not None and not vehicle.chassis.axles and vehicle.hitch is None
    sizes = size_warnings(vehicle.mass, vehicle.length, vehicle.width,
                          vehicle.chassis.wheelbase if two_axle else None,
                          None if "yaw_inertia" in vehicle.estimated else vehicle.yaw_inertia)
    for key in ("length", "width", "wheelbase", "yaw_inertia"):
        if key in sizes:
            warn(key, sizes[key])
    if "yaw_inertia" not in vehicle.estimated and "yaw_inertia" not in sizes:
        plate = plate_yaw_inertia(vehicle.mass, vehicle.outline)
        ratio = vehicle.yaw_inertia / plate
        if not 1.0 / INERTIA_FACTOR <= ratio <= INERTIA_FACTOR:
            warn("yaw_inertia", f"{vehicle.yaw_inertia:g} kg m^2 is {ratio:.3g} x that of a uniform plate of the "
                                f"vehicle's mass and outline ({plate:.0f} kg m^2, m (L^2 + W^2) / 12 for a "
                                f"rectangle); check it")
    lo, hi = STIFFNESS_RANGE
    if isinstance(vehicle.stiffness, (int, float)):
        if not lo <= vehicle.stiffness <= hi:
            warn("stiffness", f"{vehicle.stiffness:g} N/m^2 is outside the usual {lo:g} .. {hi:g} N/m^2 of cars "
                              "(the paper's 350 kN/m^2 is stiffness = \"350 kN/m^2\")")
    else:
        for face in ("front", "rear", "left", "right"):
            b = vehicle.stiffness.face(face).B
            if not lo <= b <= hi:
                warn("stiffness", f"B = {b:g} N/m^2 of the {face} is outside the usual {lo:g} .. {hi:g} N/m^2 of "
                                  "cars (CRASH3 tables print B in N/cm^2 or lb/in^2: write B = \"23 N/cm^2\")")
                break
    return out
