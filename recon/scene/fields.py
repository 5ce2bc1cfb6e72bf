"""The scene format, declared once: every table and key of a scene file, with its type, unit,
default, bounds and a one-line doc.

Everything about a key that is not physics is derived from this module:

- the loader's checks and their one-line messages (:mod:`recon.scene.reader`, used by
  :mod:`recon.scene.toml_loader`): unknown keys with a did-you-mean, types, units, bounds,
  defaults, keys that need another key;
- the dotted names of ``--set`` and ``[unknowns]`` and their units (:mod:`recon.scene.overrides`);
- the JSON Schema that ``recon schema`` prints (:mod:`recon.scene.json_schema`);
- the README's table of scene keys (:mod:`recon.scene.format_table`; a test fails when the
  README differs from it).

Adding a key is a one-place change: add a :class:`Field` to its :class:`Table` below. A key of
a simple kind (a number, integer, string, choice, boolean or ``[x, y]`` point) is then read,
checked, documented and in the schema; the code that builds the :class:`~recon.scene.model.Scene`
reads its value from the dict the reader returns (``values["key"]``). Only a rule between keys
(``speed`` or ``velocity``, ``mesh`` or ``outline``) is written by hand in the loader. A new table
is one :class:`Table` added to :data:`TABLES` (and to its parent's ``tables``).

Why a table of our own rather than pydantic, attrs/cattrs or msgspec: the loader must stay free
of code execution, deterministic and fast to import (``recon check`` loads in well under a
second, and pydantic alone costs a large part of that); our messages are of one fixed form
(``FILE: FIELD: reason`` with 0-based dotted fields, did-you-mean, units as a case file writes
them) that each library would need a translation layer for; several bounds refer to another key
(``wheelbase <= length``) and every number may be a string with a unit, which none of them
checks natively; and the same declaration must also give a README table and a JSON Schema for
TOML editors. Plain frozen dataclasses do all of that in a few hundred lines.

Units: a plain number is in the unit of its field (:attr:`Field.unit`: SI, with angles in
degrees under ``*_deg`` names, see :mod:`recon.units`); a string with a unit (``"50 km/h"``) is
converted (:mod:`recon.scene.quantity`). Bounds are in the field's unit.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "Field",
    "Table",
    "Derived",
    "REQUIRED",
    "TABLES",
    "NUMBER",
    "INTEGER",
    "STRING",
    "BOOL",
    "CHOICE",
    "POINT",
    "POINTS",
    "OUTLINE",
    "ROWS",
    "WHEELS",
    "WHEEL_STATE",
    "TABLE",
    "ARRAY",
    "FREE_TABLE",
    "STIFFNESS",
    "NUMBERS",
    "RESTITUTION",
    "IDS",
    "table",
    "field_named",
]


class _Required:
    """The default of a key that must be given."""

    def __repr__(self) -> str:
        return "REQUIRED"


#: the default of a key that must be given
REQUIRED: Any = _Required()


@dataclass(frozen=True)
class Derived:
    """A default computed from the table's other values (``0.85 x width``); ``text`` documents it."""

    text: str
    compute: Callable[[Mapping[str, Any]], Any]
    needs: tuple[str, ...] = ()  #: the keys it is computed from (all must be known)


# kinds of value
NUMBER = "number"  #: a finite number, or a string with a unit
INTEGER = "integer"  #: an integer (no unit)
STRING = "string"
BOOL = "boolean"
CHOICE = "choice"  #: a string from ``choices``
POINT = "point"  #: ``[x, y]``, two numbers in the field's unit
POINTS = "points"  #: ``[[x, y], ...]``, a polygon or polyline in the global frame
OUTLINE = "outline"  #: ``[[x, y], ...]``, a simple polygon around the CG in body axes
ROWS = "rows"  #: ``[[t, steer_deg, brake], ...]``
WHEELS = "wheels"  #: a wheel state for all four, or a table ``{all, front_left, ...}``
WHEEL_STATE = "wheel_state"  #: ``"unlocked"``, ``"locked"`` or a braking fraction 0..1
TABLE = "table"  #: a sub-table declared in :data:`TABLES`
ARRAY = "array"  #: an array of tables declared in :data:`TABLES`
FREE_TABLE = "free_table"  #: a table of numbers whose keys are not declared (``tire_params``)
#: a number (k, N/m^2), a CRASH3 table ``{A, B}`` (the table ``vehicles.stiffness``), or either form
#: per face ``{front, rear, side}`` (``left``/``right`` may replace ``side``)
STIFFNESS = "stiffness"
NUMBERS = "numbers"  #: ``[a, b, ...]``, ``min_items`` .. ``max_items`` numbers in the field's unit
RESTITUTION = "restitution"  #: a number, or the table of :data:`RESTITUTION_LAW` (e against closing speed)
IDS = "ids"  #: ``["a", "b", ...]``, ``min_items`` .. ``max_items`` distinct ids (strings)


@dataclass(frozen=True)
class Field:
    """One key of a scene table.

    Bounds (``gt``, ``ge``, ``lt``, ``le``, ``abs_le``) are numbers in :attr:`unit`, or the name of
    another key of the same table (``le="length"``), checked once that key is known.
    """

    key: str
    kind: str
    doc: str  #: one line, for the README table and the JSON Schema
    unit: str = ""  #: unit of a plain number, a pint expression ("" = dimensionless); see UNIT_TEXT
    default: Any = REQUIRED  #: REQUIRED, None (absent), a value or a Derived
    default_text: str = ""  #: how the README shows the default, when not the value itself
    gt: float | str | None = None
    ge: float | str | None = None
    lt: float | str | None = None
    le: float | str | None = None
    abs_le: float | None = None
    choices: tuple[str, ...] = ()  #: CHOICE: the values; WHEELS: the wheel keys
    nonempty: bool = True  #: STRING: must not be blank
    min_items: int = 0  #: POINTS/OUTLINE/ROWS: at least this many entries
    max_items: int = 0  #: POINTS/OUTLINE/ROWS: at most this many entries (0: no limit)
    requires: str = ""  #: a key of the same table that must be given too
    requires_text: str = ""  #: the message when it is not (default: "only with REQUIRES")
    #: a bare number outside this SI range is probably in another unit (see ``field_units``)
    typical: tuple[float, float] | None = None
    #: usual units of this quantity in case files, best first (hints and warnings)
    field_units: tuple[str, ...] = ()
    table: str = ""  #: TABLE/ARRAY: the path of the declared table (``vehicles.after_impact``)
    item_unit: tuple[str, ...] = ()  #: ROWS: the unit of each column
    #: a key of this form rather than one key: a regular expression every such key matches in full
    #: (``key`` is how it is shown, ``axleN_left``); see :attr:`Table.patterns`
    pattern: str = ""
    #: other keys that meet ``requires`` as well (``wheels`` needs ``wheelbase`` or ``axles``)
    requires_alternatives: tuple[str, ...] = ()

    @property
    def required(self) -> bool:
        """Whether the key must be given."""
        return self.default is REQUIRED


@dataclass(frozen=True)
class Table:
    """A scene table (``[impact]``) or array of tables (``[[vehicles]]``) and its keys, in order."""

    path: str  #: dotted path of the table in the document: ``impact``, ``vehicles.after_impact``
    doc: str
    fields: tuple[Field, ...]
    array: bool = False  #: an array of tables ``[[path]]``
    required: bool = False
    #: keys that are allowed and read by hand, not listed in fields (none so far)
    extra: tuple[str, ...] = field(default=())

    @property
    def keys(self) -> tuple[str, ...]:
        """The allowed keys, in order (a pattern field's keys are matched by :meth:`pattern_field`)."""
        return tuple(f.key for f in self.fields if not f.pattern) + self.extra

    @property
    def patterns(self) -> tuple[Field, ...]:
        """The fields that stand for a family of keys (``axleN_left``), by their regular expression."""
        return tuple(f for f in self.fields if f.pattern)

    def pattern_field(self, key: str) -> Field | None:
        """The pattern field whose expression ``key`` matches (None if none does)."""
        import re

        for f in self.fields:
            if f.pattern and re.fullmatch(f.pattern, key):
                return f
        return None

    def field(self, key: str) -> Field:
        """The declared field of a key (KeyError if none); a key of a pattern gives its field."""
        for f in self.fields:
            if f.key == key and not f.pattern:
                return f
        found = self.pattern_field(key)
        if found is not None:
            return found
        raise KeyError(key)

    @property
    def header(self) -> str:
        """``[impact]`` or ``[[vehicles]]``."""
        return f"[[{self.path}]]" if self.array else f"[{self.path}]"


#: how a unit is shown in messages and in the README
UNIT_TEXT = {
    "": "-",
    "m": "m",
    "s": "s",
    "kg": "kg",
    "m/s": "m/s",
    "m/s^2": "m/s^2",
    "deg": "deg",
    "deg/s": "deg/s",
    "kg*m^2": "kg m^2",
    "N/m^2": "N/m^2",
    "N/m": "N/m",
    "m^2": "m^2",
    "standard_gravity": "g",
    "N": "N",
}

#: the largest coordinate of a global position [m]
MAX_COORDINATE = 1e5
#: the largest length, width and body-axes coordinate [m]
MAX_LENGTH = 50.0
#: the largest simulated time and impact guard [s]
MAX_DURATION = 3600.0
#: the most points of an outline, a polygon or a polyline
MAX_POINTS = 1000
#: the most rows of an ``inputs`` table
MAX_ROWS = 10_000
#: the most vehicles of one combined_rest evidence
MAX_ENGAGED = 64

_SPEED_UNITS = ("km/h", "mph", "ft/s")
_LENGTH_UNITS = ("ft", "in", "cm", "mm")
_MASS_UNITS = ("lb", "t")
_STIFFNESS_UNITS = ("kN/m^2", "lbf/in^2", "psi")
_ANGLE_UNITS = ("rad",)

OBSTACLE_KINDS = ("wall", "pole", "barrier")
CONFIGURATIONS = ("corner-to-side", "front-to-front", "front-to-rear", "side-swipe")
CORNERS = ("front-right", "front-left", "rear-right", "rear-left")
SIDES = ("right", "left", "front", "rear")
MESH_UNITS = ("m", "cm", "mm", "in")
MESH_AXES = ("+x", "-x", "+y", "-y", "+z", "-z")
WHEEL_NAMES = ("front_left", "front_right", "rear_left", "rear_right")
#: the most axles a vehicle may give (``axles = [...]``); their wheels are named by AXLE_WHEEL_PATTERN
MAX_AXLES = 12
#: the wheel keys of a vehicle with ``axles``: ``axleN`` (both wheels of the N-th axle, 1 = the first
#: listed, the frontmost) and ``axleN_left``, ``axleN_right`` (one wheel)
AXLE_PATTERN = r"axle([1-9][0-9]?)"
AXLE_WHEEL_PATTERN = r"axle([1-9][0-9]?)_(left|right)"
#: the wheel keys of a vehicle with axles = [...], as fields of a pattern
_AXLE_WHEEL_FIELDS = (
    ("axleN", AXLE_PATTERN, "both wheels of the N-th axle (1: the first listed); only with axles"),
    ("axleN_left", AXLE_WHEEL_PATTERN.replace("(left|right)", "left"), "the left wheel of the N-th axle; only with axles"),
    ("axleN_right", AXLE_WHEEL_PATTERN.replace("(left|right)", "right"), "the right wheel of the N-th axle; only with "
     "axles"),
)

WHEEL_STATES = ("unlocked", "locked")
EVIDENCE_KINDS = ("rest", "passed", "impact_point", "delta_v", "crushed_area", "post_velocity",
                  "post_yaw_rate_deg_s", "pdof_deg", "crush_profile", "edr", "combined_rest")
#: the faces a stiffness table may name (``side`` = both ``left`` and ``right``)
STIFFNESS_FACES = ("front", "rear", "side", "left", "right")
#: the faces of a crush profile (a side profile names its side)
PROFILE_FACES = ("front", "rear", "left", "right")
TIRE_MODELS_BUILT_IN = ("coulomb", "linear", "fiala", "dugoff", "magic_formula")

# --------------------------------------------------------------------------- tables

SCENE = Table("scene", "the scene's name", (
    Field("name", STRING, "the scene's name, used in results and pictures"),
    Field("description", STRING, "free text", default="", default_text='""', nonempty=False),
), required=True)

IMPACT = Table("impact", "the impact model and its settings", (
    Field("model", STRING, '"incremental" (the paper\'s method), "rigid" or a registered plugin (recon models)',
          default="incremental"),
    Field("mu", NUMBER, "Coulomb friction between the bodies (Eq. 5)", default=0.5, ge=0.0, le=2.0),
    Field("dt", NUMBER, "impact time step (the paper's delta t)", unit="s", default=1e-3, ge=1e-5, le=0.05,
          field_units=("ms",)),
    Field("restitution", RESTITUTION, "e: rigid, Newton's along the normal; incremental, the unloading law (the "
          "rebound's normal impulse is e times the compression's); or { closing_speed = [...], e = [...] }: e "
          "against the closing speed at first contact, linear between rows", default=0.0, ge=0.0, le=1.0,
          table="impact.restitution"),
    Field("max_duration", NUMBER, 'an impact still going after this long is ended and reported '
          '(ended_by = "max_duration")', unit="s", default=0.5, ge=1e-3, le=MAX_DURATION),
    Field("interface_points", INTEGER, "evenly spaced transverse lines of the interface, added to those "
          "through every corner", default=16, ge=2, le=200),
    Field("impact_point", POINT, "rigid model: global point of the impulse", unit="m", default=None,
          default_text="first contact", abs_le=MAX_COORDINATE),
    Field("impact_plane_deg", NUMBER, "rigid model: direction of the impact plane, CCW from +x", unit="deg",
          default=None, default_text="struck surface", abs_le=360.0),
))

SIMULATION = Table("simulation", "time stepping and the end of the run", (
    Field("duration", NUMBER, "longest simulated time", unit="s", default=10.0, gt=0.0, le=MAX_DURATION),
    Field("dt", NUMBER, "time step outside impacts (the tire phase); near contact and during impacts the step "
          "is [impact] dt", unit="s", default=0.005, ge=1e-4, le=0.05, field_units=("ms",)),
    Field("output_interval", NUMBER, "trajectory sample spacing (samples land exactly on its multiples)",
          unit="s", default=0.01, ge=1e-3, le=MAX_DURATION),
    Field("stop_at_rest", BOOL, "end the run once every vehicle is at rest", default=True),
    Field("rest_speed", NUMBER, "a vehicle slower than this and turning slower than rest_yaw_rate_deg_s is "
          "at rest: its velocities are set to zero until an impact", unit="m/s", default=0.02, gt=0.0, le=1.0),
    Field("rest_yaw_rate_deg_s", NUMBER, "see rest_speed", unit="deg/s", default=0.5, gt=0.0, le=10.0),
))

ROAD = Table("road", "tire-road friction and gravity", (
    Field("mu", NUMBER, "tire-road friction outside every zone", default=0.8, ge=0.0, le=2.0),
    Field("gravity", NUMBER, "", unit="m/s^2", default=9.81, ge=0.1, le=100.0),
    Field("zones", ARRAY, "friction zones; the first zone that holds a wheel sets its mu", default=None,
          default_text="none", table="road.zones"),
))

ZONES = Table("road.zones", "a polygon of road with its own friction (gravel, grass, ice)", (
    Field("polygon", POINTS, "global frame", unit="m", min_items=3, max_items=MAX_POINTS, abs_le=MAX_COORDINATE),
    Field("mu", NUMBER, "tire-road friction in the zone", ge=0.0, le=2.0),
    Field("name", STRING, "", default="", default_text='""', nonempty=False),
), array=True)

#: the keys of the four-wheel model need its wheelbase
_CHASSIS: dict[str, Any] = {"requires": "wheelbase", "requires_alternatives": ("axles",),
                            "requires_text": "missing: {key} needs the four-wheel model, give wheelbase [m] "
                                             "(or axles = [...])"}
#: the keys of the two-axle form, which axles = [...] replaces
_TWO_AXLES: dict[str, Any] = {"requires": "wheelbase",
                              "requires_text": "missing: {key} needs the four-wheel model, give wheelbase [m]"}

VEHICLES = Table("vehicles", "the vehicles, at least one", (
    Field("id", STRING, "unique name, the key in results"),
    Field("use", STRING, 'a vehicle file (TOML, one [vehicle] table of these keys), relative to the scene; '
          'keys given here win', default=None, default_text="none"),
    Field("mass", NUMBER, "", unit="kg", ge=1.0, le=1e6, field_units=_MASS_UNITS),
    Field("yaw_inertia", NUMBER, "about the CG; estimated from mass, length and width when absent (marked "
          "estimated)", unit="kg*m^2", default=None, default_text="estimated", ge=0.01, le=1e9,
          field_units=("lb*ft^2", "slug*ft^2")),
    Field("length", NUMBER, "overall length", unit="m", default=None, default_text="required**", ge=0.1,
          le=MAX_LENGTH, field_units=_LENGTH_UNITS),
    Field("width", NUMBER, "overall width", unit="m", default=None, default_text="required**", ge=0.1,
          le=MAX_LENGTH, field_units=_LENGTH_UNITS),
    Field("cg_to_front", NUMBER, "CG behind the front of the rectangle (an off-centre CG); not with outline "
          "or mesh", unit="m", default=None, default_text="length / 2", gt=0.0, lt="length",
          field_units=_LENGTH_UNITS),
    Field("stiffness", STIFFNESS, "k of the linear-plastic spring, force per crushed area (Eq. 6); or CRASH3 "
          "{ A = N/m, B = N/m^2 }; either form may be given per face { front, rear, side } (left/right may "
          "replace side)", unit="N/m^2", ge=100.0, le=1e10, typical=(5e4, 5e6), field_units=_STIFFNESS_UNITS,
          table="vehicles.stiffness"),
    Field("position", POINT, "CG at t = 0, [x, y] in the global frame", unit="m", default=None,
          default_text="required*", abs_le=MAX_COORDINATE, field_units=_LENGTH_UNITS),
    Field("heading_deg", NUMBER, "heading at t = 0, CCW from +x", unit="deg", default=None,
          default_text="required*", abs_le=720.0, field_units=_ANGLE_UNITS),
    Field("speed", NUMBER, "along the heading; give speed or velocity", unit="m/s", default=None,
          default_text="one of them", abs_le=100.0, typical=(0.0, 40.0), field_units=_SPEED_UNITS),
    Field("velocity", POINT, "[vx, vy] in the global frame; give speed or velocity", unit="m/s", default=None,
          default_text="one of them", abs_le=100.0, field_units=_SPEED_UNITS),
    Field("yaw_rate_deg_s", NUMBER, "CCW positive", unit="deg/s", default=0.0, abs_le=3600.0,
          field_units=("rad/s",)),
    Field("outline", OUTLINE, "[[x, y], ...] in body axes; a simple polygon with the CG inside", unit="m",
          default=None, default_text="rectangle", min_items=3, max_items=MAX_POINTS, abs_le=MAX_LENGTH),
    Field("mesh", STRING, 'a 3-D model (STL, OBJ, GLB, PLY; relative to the file that names it): its plan '
          'view becomes the outline', default=None, default_text="none"),
    Field("mesh_units", CHOICE, "unit of the mesh's coordinates", default="m", choices=MESH_UNITS,
          requires="mesh", requires_text='only with mesh = "FILE" (a 3-D mesh of the vehicle)'),
    Field("mesh_up_axis", CHOICE, "the mesh's up direction", default="+z", choices=MESH_AXES, requires="mesh",
          requires_text='only with mesh = "FILE" (a 3-D mesh of the vehicle)'),
    Field("mesh_forward_axis", CHOICE, "the mesh's forward direction", default="+x", choices=MESH_AXES,
          requires="mesh", requires_text='only with mesh = "FILE" (a 3-D mesh of the vehicle)'),
    Field("mesh_cg", POINT, "the CG in the mesh's plan coordinates (after units and axes)", unit="m",
          default=None, default_text="centre of the footprint", abs_le=MAX_LENGTH, requires="mesh",
          requires_text='only with mesh = "FILE" (a 3-D mesh of the vehicle)'),
    Field("wheelbase", NUMBER, "gives the vehicle four wheels and tires; without it the body coasts", unit="m",
          default=None, default_text="none", gt=0.0, le="length", field_units=_LENGTH_UNITS),
    Field("track_front", NUMBER, "front track", unit="m", default=Derived("0.85 x width", lambda v: 0.85 * v["width"], ("width",)),
          gt=0.0, le="width", **_TWO_AXLES, field_units=_LENGTH_UNITS),
    Field("track_rear", NUMBER, "rear track", unit="m", default=Derived("0.85 x width", lambda v: 0.85 * v["width"], ("width",)),
          gt=0.0, le="width", **_TWO_AXLES, field_units=_LENGTH_UNITS),
    Field("cg_to_front_axle", NUMBER, "static wheel loads follow from it", unit="m",
          default=Derived("wheelbase / 2", lambda v: 0.5 * v["wheelbase"], ("wheelbase",)), gt=0.0, lt="wheelbase",
          **_TWO_AXLES, field_units=_LENGTH_UNITS),
    Field("axles", ARRAY, "instead of wheelbase, track_* and cg_to_front_axle: the axles, front to back, two or "
          "more (one for a towed vehicle), each { x, track, steered, dual }; their wheels are axleN_left and "
          "axleN_right", default=None, default_text="none", table="vehicles.axles", min_items=1,
          max_items=MAX_AXLES),
    Field("wheels", WHEELS, '"unlocked", "locked" or a braking fraction 0..1 for all wheels, or a table '
          '{all, front_left, front_right, rear_left, rear_right} (with axles: {all, axleN, axleN_left, axleN_right})',
          default="unlocked", choices=("all",) + WHEEL_NAMES, **_CHASSIS),
    Field("rolling_resistance", NUMBER, "of the wheel load, on wheels that are not locked", default=0.01, ge=0.0,
          le=1.0, **_CHASSIS),
    Field("steer_deg", NUMBER, "the steered wheels (the front axle; with axles, those with steered = true), to "
          "the left positive", unit="deg", default=0.0, abs_le=90.0, **_CHASSIS),
    Field("tire_model", STRING, "coulomb, linear, fiala, dugoff, magic_formula or a plugin (recon models)",
          default="linear", **_CHASSIS),
    Field("tire_params", FREE_TABLE, "the model's parameters, e.g. { cornering_stiffness = 60000.0 }",
          default=None, default_text="model defaults", **_CHASSIS),
    Field("inputs", ROWS, "rows [t, steer_deg, brake], linear between rows and held past the ends; steer "
          "replaces steer_deg, brake acts on every unlocked wheel", default=None, default_text="none",
          min_items=1, max_items=MAX_ROWS, item_unit=("s", "deg", ""), **_CHASSIS),
    Field("cg_height", NUMBER, "CG above the road: the wheel loads then carry the quasi-static load transfer "
          "of the CG acceleration; without it they are static", unit="m", default=None, default_text="none",
          gt=0.0, le=5.0, **_CHASSIS, field_units=("mm", "cm", "in")),
    Field("roll_share_front", NUMBER, "the front axle's share of the lateral load transfer (with axles: each "
          "axle's share is its share of the static load)", default=0.5, ge=0.0,
          le=1.0, requires="cg_height",
          requires_text="only with cg_height [m] (the lateral load transfer needs the CG height)"),
    Field("after_impact", TABLE, "damage applied when the vehicle's first impact ends (scenes/README.md)",
          default=None, default_text="none", table="vehicles.after_impact", **_CHASSIS),
    Field("pre_impact", TABLE, "the driver's last seconds before first contact, computed backwards from it "
          "(t = 0); needs a contact configuration at t = 0", default=None, default_text="none",
          table="vehicles.pre_impact", **_CHASSIS),
    Field("hitch", TABLE, "this vehicle is towed: coupled to another (a semitrailer, a trailer); its position, "
          "heading and velocity at t = 0 follow from the towing vehicle's", default=None, default_text="none",
          table="vehicles.hitch"),
), array=True, required=True)

AXLES = Table("vehicles.axles", "one axle: two wheels at +-track/2 (README: Many axles)", (
    Field("x", NUMBER, "the axle ahead of the CG (behind it: negative), body axes", unit="m", abs_le=MAX_LENGTH,
          field_units=_LENGTH_UNITS),
    Field("track", NUMBER, "between its left and right wheels (dual tires: between the pairs' centres)", unit="m",
          gt=0.0, le=MAX_LENGTH, field_units=_LENGTH_UNITS),
    Field("steered", BOOL, "its wheels turn by steer_deg (and the inputs' steer)", default=False),
    Field("dual", BOOL, "twin tires each side: two tires at the pair's centre, each with half its load (not steered)",
          default=False),
), array=True)

HITCH = Table("vehicles.hitch", "the coupling of a towed vehicle (README: Trailers)", (
    Field("to", STRING, "the id of the towing vehicle"),
    Field("at", POINT, "the coupling point on the towing vehicle (fifth wheel, tow ball), its body axes", unit="m",
          abs_le=MAX_LENGTH, field_units=_LENGTH_UNITS),
    Field("kingpin", POINT, "the same point on this vehicle (kingpin, drawbar eye), its body axes; inside its outline",
          unit="m", abs_le=MAX_LENGTH, field_units=_LENGTH_UNITS),
    Field("articulation_limit_deg", NUMBER, "the articulation stop: the articulation stays within +- this",
          unit="deg", default=90.0, gt=0.0, le=180.0, field_units=_ANGLE_UNITS),
    Field("articulation_deg", NUMBER, "the articulation at t = 0: the towing vehicle's heading minus this one's",
          unit="deg", default=0.0, abs_le=180.0, field_units=_ANGLE_UNITS),
    Field("release_force", NUMBER, "the coupling breaks when its force exceeds this", unit="N", default=None,
          default_text="never", gt=0.0, le=1e9, field_units=("kN", "lbf")),
))

AFTER_IMPACT = Table("vehicles.after_impact", "damage and driver reaction when the first impact ends", (
    Field("wheels", WHEEL_STATE, "one state for all four", default=None, default_text="unchanged"),
) + tuple(
    Field(w, WHEEL_STATE, f"the {w.replace('_', ' ')} wheel's state", default=None, default_text="unchanged")
    for w in WHEEL_NAMES
) + (
    Field("rolling_resistance", NUMBER, "added to every wheel's", default=0.0, ge=0.0, le=1.0),
    Field("steer_deg", NUMBER, "steered wheels knocked over by the crush (overrides steering)", unit="deg",
          default=None, default_text="unchanged", abs_le=90.0),
    Field("drag", NUMBER, "body-on-tire and underbody drag: a deceleration drag x g against the CG velocity",
          unit="standard_gravity", default=0.0, ge=0.0, le=2.0),
    Field("wheel_damage", CHOICE, '"auto": lock the wheels the crush reaches (jam_distance)', default="off",
          choices=("off", "auto")),
    Field("jam_distance", NUMBER, "the auto rule's reach from a wheel", unit="m", default=0.1, gt=0.0, le=2.0),
    Field("inputs", ROWS, "rows [t, steer_deg, brake], times from the impact's end", default=None,
          default_text="none", min_items=1, max_items=MAX_ROWS, item_unit=("s", "deg", "")),
) + tuple(Field(key, WHEEL_STATE, "the state of " + doc, default=None, default_text="unchanged", pattern=pattern)
          for key, pattern, doc in _AXLE_WHEEL_FIELDS))

#: [s] the longest pre-impact phase (a driver's last seconds, not a journey)
MAX_PRE_IMPACT = 120.0

PRE_IMPACT = Table("vehicles.pre_impact", "the motion before first contact, computed backwards from the contact "
                   "pose and speed (t = 0)", (
    Field("duration", NUMBER, "the phase starts this long before first contact, at the reaction point (the "
          "driver perceives and begins to react); the run starts at the earliest vehicle's", unit="s",
          default=None, default_text="duration or distance", gt=0.0, le=MAX_PRE_IMPACT, field_units=("ms",)),
    Field("distance", NUMBER, "or: the reaction point is this far before first contact along the CG path",
          unit="m", default=None, default_text="duration or distance", gt=0.0, le=5000.0,
          field_units=_LENGTH_UNITS),
    Field("reaction_time", NUMBER, "from the reaction point to the response: braking and steer_deg begin",
          unit="s", default=0.0, ge=0.0, le=MAX_PRE_IMPACT, field_units=("ms",)),
    Field("brake_lag", NUMBER, "the brake force rises linearly from zero to full over this time after the "
          "response", unit="s", default=0.0, ge=0.0, le=5.0, field_units=("ms",)),
    Field("braking", NUMBER, "the response's braking, a fraction 0..1 of full braking on every wheel (1: "
          "locked wheels, mu g)", default=None, default_text="none", ge=0.0, le=1.0),
    Field("deceleration_g", NUMBER, "or: the response's braking as the deceleration it gives on [road] mu "
          "(the braking fraction (deceleration_g - rolling_resistance) / mu)", unit="standard_gravity",
          default=None, default_text="none", gt=0.0, le=2.0),
    Field("steer_deg", NUMBER, "the response's front steer angle, to the left positive (from the response on)",
          unit="deg", default=None, default_text="the vehicle's steer_deg", abs_le=90.0),
    Field("inputs", ROWS, "rows [t, steer_deg, brake], t in s before first contact (t <= 0), linear between "
          "rows; instead of reaction_time, brake_lag, braking, deceleration_g and steer_deg", default=None,
          default_text="none", ge=-MAX_PRE_IMPACT, le=0.0, min_items=1, max_items=MAX_ROWS,
          item_unit=("s", "deg", "")),
))

CRASH3 = Table("vehicles.stiffness", "CRASH3 coefficients of a face: F / w = A + B C (Campbell, SAE 740565)", (
    Field("A", NUMBER, "force per metre of damage width at the first millimetre of crush", unit="N/m", ge=0.0,
          le=1e8, field_units=("N/cm", "lbf/in")),
    Field("B", NUMBER, "force per metre of width per metre of crush: an area stiffness, the k of Eq. (6)",
          unit="N/m^2", ge=100.0, le=1e10, field_units=("N/cm^2", "lbf/in^2")),
))

RESTITUTION_LAW = Table("impact.restitution", "a speed-dependent restitution: e falls as the closing speed "
                        "rises (SAE 931842; Antonetti, SAE 980552)", (
    Field("closing_speed", NUMBERS, "closing speeds at the impact point at first contact, increasing", unit="m/s",
          ge=0.0, le=100.0, min_items=2, max_items=50, field_units=_SPEED_UNITS),
    Field("e", NUMBERS, "the restitution at each closing speed (constant beyond the first and the last)",
          ge=0.0, le=1.0, min_items=2, max_items=50),
))

WHEEL_TABLE = Table("vehicles.wheels", "wheel states by wheel", (
    Field("all", WHEEL_STATE, "the state of every wheel not named", default="unlocked"),
) + tuple(Field(w, WHEEL_STATE, f"the {w.replace('_', ' ')} wheel", default=None, default_text="all")
          for w in WHEEL_NAMES) + tuple(
    Field(key, WHEEL_STATE, doc, default=None, default_text="all" if key == "axleN" else "axleN", pattern=pattern)
    for key, pattern, doc in _AXLE_WHEEL_FIELDS))

PLACEMENT = Table("placement", "first contact: recon computes the striking vehicle's position and heading", (
    Field("configuration", CHOICE, "figures in scenes/README.md", default="corner-to-side", choices=CONFIGURATIONS),
    Field("striking", STRING, "vehicle id; gives neither position nor heading_deg"),
    Field("corner", CHOICE, "corner of the striking vehicle (corner-to-side only)", default=None,
          default_text="required for corner-to-side", choices=CORNERS),
    Field("struck", STRING, "vehicle id"),
    Field("side", CHOICE, "side of the struck vehicle (corner-to-side, side-swipe: right or left)", default=None,
          default_text="required for corner-to-side and side-swipe", choices=SIDES),
    Field("offset", NUMBER, "for right/left, how far forward of the struck CG; for front/rear, how far to its "
          "left", unit="m", default=0.0, abs_le=MAX_LENGTH),
    Field("angle_deg", NUMBER, "heading of the striking vehicle minus heading of the struck vehicle (modulo 360: "
          "315 is -45)", unit="deg", default=None,
          default_text="required for corner-to-side; 180 front-to-front, 0 otherwise", abs_le=360.0),
))

OBSTACLES = Table("obstacles", "fixed walls, poles and barriers", (
    Field("id", STRING, "unique among vehicles and obstacles"),
    Field("kind", CHOICE, "", choices=OBSTACLE_KINDS),
    Field("polygon", POINTS, "[[x, y], ...], global frame; one geometry", unit="m", default=None,
          default_text="one geometry", min_items=3, max_items=MAX_POINTS, abs_le=MAX_COORDINATE),
    Field("center", POINT, "a pole (a 48-sided polygon) with radius; one geometry", unit="m", default=None,
          default_text="one geometry", abs_le=MAX_COORDINATE),
    Field("radius", NUMBER, "of the pole", unit="m", default=None, default_text="with center", ge=0.01,
          le=MAX_LENGTH, requires="center", requires_text="only with center (a pole)"),
    Field("polyline", POINTS, "a wall or kerb line: the band of width thickness along it; one geometry",
          unit="m", default=None, default_text="one geometry", min_items=2, max_items=MAX_POINTS,
          abs_le=MAX_COORDINATE),
    Field("thickness", NUMBER, "of the polyline's band", unit="m", default=None, default_text="with polyline",
          ge=0.01, le=MAX_LENGTH, requires="polyline", requires_text="only with polyline (a wall or kerb line)"),
    Field("stiffness", NUMBER, "absent = rigid: all the crush goes to the vehicle", unit="N/m^2", default=None,
          default_text="rigid", ge=100.0, le=1e10, field_units=_STIFFNESS_UNITS),
), array=True)

EVIDENCE = Table("evidence", "what was found at the scene (recon fit, recon montecarlo)", (
    Field("vehicle", STRING, "vehicle id", default=None, default_text="required (vehicles with combined_rest)"),
    Field("rest", POINT, "rest position; one kind of evidence", unit="m", default=None, default_text="one kind",
          abs_le=MAX_COORDINATE),
    Field("passed", POINT, "a point the CG path went through (a tire mark); one kind", unit="m", default=None,
          default_text="one kind", abs_le=MAX_COORDINATE),
    Field("impact_point", POINT, "where the vehicle's first impact began; one kind", unit="m", default=None,
          default_text="one kind", abs_le=MAX_COORDINATE),
    Field("delta_v", NUMBER, "of the vehicle's first impact; one kind", unit="m/s", default=None,
          default_text="one kind", ge=0.0, le=200.0, field_units=_SPEED_UNITS),
    Field("crushed_area", NUMBER, "of the vehicle's first impact; one kind", unit="m^2", default=None,
          default_text="one kind", ge=0.0, le=1000.0),
    Field("post_velocity", POINT, "[vx, vy] global, the vehicle's velocity when its first impact ends (separation); "
          "one kind", unit="m/s", default=None, default_text="one kind", abs_le=200.0, field_units=_SPEED_UNITS),
    Field("post_yaw_rate_deg_s", NUMBER, "the yaw rate when its first impact ends, CCW positive; one kind",
          unit="deg/s", default=None, default_text="one kind", abs_le=3600.0, field_units=("rad/s",)),
    Field("pdof_deg", NUMBER, "principal direction of force of its first impact, SAE J224: in the vehicle's axes, "
          "0 = from straight ahead, clockwise positive; one kind", unit="deg", default=None, default_text="one kind",
          abs_le=360.0, field_units=_ANGLE_UNITS),
    Field("crush_profile", TABLE, "residual crush depths of its first impact (CRASH3's L, D, C1..Cn); one kind",
          default=None, default_text="one kind", table="evidence.crush_profile"),
    Field("edr", TABLE, "an event data recorder's download (49 CFR Part 563): its pre-crash and crash-pulse CSV "
          "files, compared with what the run's recorder would have stored; one kind (it takes no tolerance or std)",
          default=None, default_text="one kind", table="evidence.edr"),
    # -- engaged vehicles (issue 22): the rest of several vehicles' common CG
    Field("combined_rest", POINT, "rest position of the common (mass-weighted) CG of vehicles (an engaged pair); "
          "one kind", unit="m", default=None, default_text="one kind", abs_le=MAX_COORDINATE, requires="vehicles",
          requires_text='needs vehicles = ["a", "b"]: the vehicles whose common CG came to rest there',
          field_units=_LENGTH_UNITS),
    Field("vehicles", IDS, "with combined_rest (instead of vehicle): the vehicles of the common CG", default=None,
          default_text="none", min_items=2, max_items=MAX_ENGAGED, requires="combined_rest",
          requires_text="only with combined_rest (a single vehicle's evidence names vehicle)"),
    Field("tolerance", NUMBER, "met within it (in the unit of the evidence); or std", default=None,
          default_text="tolerance or std", gt=0.0, le=1e5),
    Field("std", NUMBER, "a standard deviation, met within 2 of them; or tolerance", default=None,
          default_text="tolerance or std", gt=0.0, le=1e5),
    Field("rest_heading_deg", NUMBER, "with rest: the rest heading", unit="deg", default=None,
          default_text="none", abs_le=360.0, requires="rest", requires_text="only with rest"),
    Field("heading_tolerance_deg", NUMBER, "of rest_heading_deg", unit="deg", default=None,
          default_text="with rest_heading_deg", gt=0.0, le=180.0),
    Field("heading_std_deg", NUMBER, "of rest_heading_deg, a standard deviation", unit="deg", default=None,
          default_text="with rest_heading_deg", gt=0.0, le=180.0),
    Field("note", STRING, "free text", default="", default_text='""', nonempty=False),
), array=True)

CRUSH_PROFILE = Table("evidence.crush_profile", "a crush profile, measured square to the original face", (
    Field("face", CHOICE, "the crushed face", choices=PROFILE_FACES),
    Field("width", NUMBER, "damage width L: the stations C1..Cn are equally spaced across it", unit="m", gt=0.0,
          le=MAX_LENGTH, field_units=_LENGTH_UNITS),
    Field("offset", NUMBER, "D, to the centre of the damage: front and rear from the centreline, positive to the "
          "right; a side from the CG, positive forward", unit="m", default=0.0, abs_le=MAX_LENGTH,
          field_units=_LENGTH_UNITS),
    Field("depths", NUMBERS, "C1..Cn: front and rear from the left, a side from the rear", unit="m", ge=0.0,
          le=MAX_LENGTH, min_items=2, max_items=100, field_units=_LENGTH_UNITS),
))

# -- engaged vehicles (issue 22): pairs welded at the end of their first impact's compression
ENGAGED = Table("engaged", "pairs of vehicles that stay engaged after their first impact: welded at the end of its "
                "compression (Eq. 10), they move as one body, each on its own wheels", (
    Field("vehicles", IDS, "the two vehicles; a vehicle is in at most one engaged pair", min_items=2,
          max_items=2),
    Field("release_force", NUMBER, "the weld breaks when the force it carries exceeds this (the force on each "
          "vehicle, from the step after it formed)", unit="N", default=None, default_text="never", gt=0.0,
          le=1e9, field_units=("kN", "lbf")),
), array=True)

# -- edr: an event data recorder's download as evidence (recon.scene.edr reads the files) --------------
#: [s] the recorder's time zero minus first contact: Part 563's time zero is the algorithm's wake-up
#: (or 0.8 km/h of delta-V within 20 ms), a few milliseconds after contact
MAX_TIME_OFFSET = 0.1
MIN_TIME_OFFSET = -0.05
#: [s] Part 563 Table I note 1: a pre-crash sample may lie up to 1.0 s before its nominal time
MAX_PRECRASH_OFFSET = 1.0

EDR = Table("evidence.edr", "an event data recorder's download: two CSV files as the CDR report prints its tables "
            "(README, Event data recorders)", (
    Field("precrash", STRING, "the pre-crash table: time_s (<= 0), speed_kmh | speed_mph | speed_m_s, optional "
          "accelerator_pct, service_brake, abs_active, steering_deg; relative to the scene file", default=None,
          default_text="precrash or pulse"),
    Field("pulse", STRING, "the crash pulse: time_ms (>= 0), delta_v_longitudinal_kmh (or _mph, _m_s), optional "
          "delta_v_lateral_kmh (SAE J670: y to the right); relative to the scene file", default=None,
          default_text="precrash or pulse"),
    Field("module", POINT, "the module's position in body axes (x forward, y left)", unit="m", default=None,
          default_text="the CG", abs_le=MAX_LENGTH, field_units=_LENGTH_UNITS),
    Field("speed_std", NUMBER, "standard deviation of each recorded pre-crash speed (Part 563: +-1 km/h)",
          unit="m/s", default=1.0 / 3.6, default_text='"1 km/h"', gt=0.0, le=20.0, field_units=_SPEED_UNITS),
    Field("delta_v_std_pct", NUMBER, "standard deviation of the recorded delta-V, percent of its maximum (Part 563: "
          "+-10 %)", default=10.0, gt=0.0, le=100.0),
    Field("time_offset", NUMBER, "the recorder's time zero minus first contact", unit="s", default=0.0,
          ge=MIN_TIME_OFFSET, le=MAX_TIME_OFFSET, field_units=("ms",)),
    Field("precrash_offset_max", NUMBER, "how far before its nominal time the last pre-crash sample may lie (the "
          "asynchronous offset, a nuisance in [-this, 0])", unit="s", default=None,
          default_text="one sample interval", ge=0.0, le=MAX_PRECRASH_OFFSET, field_units=("ms",)),
    Field("steering_ratio", NUMBER, "steering-wheel angle over the front wheels' steer angle (steering_deg is the "
          "steering wheel's)", default=16.0, gt=1.0, le=50.0),
))

#: ``[unknowns]`` maps dotted names to priors: read by :mod:`recon.scene.evidence`, not by fields
UNKNOWNS = Table("unknowns", '"dotted.name" = [lo, hi], {uniform = [lo, hi]}, {normal = [mean, std]} or '
                 "{triangular = [lo, mode, hi]}, in the unit of the named key", ())

#: The document's top-level tables, in order.
TOP = (SCENE, IMPACT, SIMULATION, ROAD, VEHICLES, PLACEMENT, OBSTACLES, ENGAGED, EVIDENCE, UNKNOWNS)

#: Every table by its dotted path.
TABLES: dict[str, Table] = {t.path: t for t in TOP + (ZONES, AFTER_IMPACT, PRE_IMPACT, WHEEL_TABLE, CRASH3,
                                                      CRUSH_PROFILE, EDR, RESTITUTION_LAW, AXLES, HITCH)}

#: A vehicle file (``use = "vehicles/x.toml"``) holds one ``[vehicle]`` table of these keys.
VEHICLE_FILE_KEYS = tuple(f.key for f in VEHICLES.fields if f.key != "use")


def table(path: str) -> Table:
    """The declared table at a dotted path (``vehicles.after_impact``)."""
    return TABLES[path]


def field_named(table_path: str, key: str) -> Field:
    """The declared field ``key`` of a table."""
    return TABLES[table_path].field(key)
