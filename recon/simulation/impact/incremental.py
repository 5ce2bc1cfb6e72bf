"""The incremental (time-stepped) impact model of the paper, section 2 and procedure 2.6.

Each step: (2) the new total crushed region Delta S_i is the overlap of the current deformed
outlines and F_n = K sum(Delta S_i) (Eqs. 6-7); (3)-(4) it is split between the vehicles by
the folded interface (Eq. 9), which also gives the impact point and the impact plane (section
2.4, Eq. 11); (5) the normal impulse F_n dt and the Coulomb friction impulse (Eqs. 4-5) act at
the impact point; the engine then (6) updates velocities and, next step, positions (Eqs.
12-13); (7) the impact ends when a step adds no crushed area (Eq. 10). The crushed parts are
cut off the outlines for good: the bodies are plastic.

Two extensions, both off by default (a plain number ``stiffness`` and ``restitution = 0`` run
the paper's method unchanged, bit for bit):

* CRASH3 stiffness (``stiffness = { A = ..., B = ... }``, per face): the force is
  ``F = A w + B S`` of each vehicle, common to both, which generalises Eqs. (6)-(9); see
  :mod:`recon.simulation.impact.crash3` for the derivation, the width w and the face rule.
* Restitution ``e``: after the compression an unloading phase gives back the normal impulse
  ``e P_c``; see :mod:`recon.simulation.impact.restitution`. Its steps need no overlap: they act at the
  last impact point and plane, fixed in A's body axes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry.polygon import orient

from recon.geometry.kernels import clean_ring, clip_ears, is_clear_ring, ring_signed_area
from recon.geometry.outline import as_outline, outline_polygon, polygonal_parts, relative_pose
from recon.geometry.overlap_kernels import CERTIFIED
from recon.impact import ImpactStep, Participant
from recon.scene.model import RestitutionLaw
from recon.simulation.impact import crash3, crush
from recon.simulation.impact import crush_kernels as kernels
from recon.simulation.impact import restitution as unloading
from recon.simulation.impact.contact import (
    DEGENERATE_SINE,
    MIN_OVERLAP_AREA,
    a_to_b,
    a_to_world,
    count_overlap,
    overlap_in_a,
    rings_of,
)

__all__ = ["IncrementalImpact", "IncrementalState"]

#: a cut outline keeps at most this many vertices: beyond it, its smallest ears are cut off
#: (:func:`recon.geometry.kernels.clip_ears`), which only ever removes area, and the area removed
#: counts as crush (the crushed area reported is always the area the outline lost)
MAX_OUTLINE_VERTICES = 64
#: [m] every vertex of a cut outline is at least this far from the edges it is not on, so that the
#: outline stays a simple polygon wherever it is placed (rounding at 1e5 m is about 1e-11 m)
OUTLINE_CLEARANCE = 1e-9


#: phases of an impact with restitution
COMPRESSION, UNLOADING, DONE = "compression", "unloading", "done"


@dataclass
class IncrementalState:
    """Per-impact state: the accumulated crush that sets F_n, and the unloading's bookkeeping."""

    total_crushed_area: float = 0.0  #: [m^2] sum of Delta S_i (Eq. 7)
    crushed_area_a: float = 0.0  #: [m^2]
    crushed_area_b: float = 0.0  #: [m^2]
    steps: int = 0
    repairs: list = field(default_factory=list)
    #: CRASH3 coefficients acting on A and B (None: the paper's single k of both); see crash3
    faces: dict | None = None
    face_names: dict = field(default_factory=dict)  #: {"a": "front", "b": "right"}: the face crushed
    start_outlines: dict = field(default_factory=dict)  #: {"a": outline, "b": outline} at the impact's start
    paper_k: dict = field(default_factory=dict)  #: {"a": k, "b": k} of the paper's model (no CRASH3 table)
    width: float = 0.0  #: [m] the interface span w, never decreasing
    phase: str = COMPRESSION
    compression_impulse: float = 0.0  #: [N s] P_c
    compression_work: float = 0.0  #: [J] W_c, work of the normal impulses in the compression
    peak_force: float = 0.0  #: [N] F_n at the end of the compression
    release: float = 0.0  #: [N s] the spring's normal impulse so far (it releases e P_c in all)
    spring_phase: float = 0.0  #: [rad] of the unloading spring (pi/2: released)
    unloading_work: float = 0.0  #: [J] energy the unloading gave back so far
    rebound: float = 0.0  #: [m] how far the surfaces moved apart while the unloading pushed
    e: float | None = None  #: [-] this impact's restitution (set at its first contact step)
    last_point: np.ndarray | None = None  #: [m] last impact point, A's body axes
    last_plane: float = 0.0  #: [rad] last impact plane, relative to A's heading
    #: what the last step knew of the outlines it returned, by role ("a", "b"): a cache, so that
    #: the next step does not build them again (see :func:`_outline_shape`)
    shapes: dict = field(default_factory=dict, repr=False, compare=False)


class _Shape:
    """An outline (body axes) with its shoelace area, a clearance it is known to have
    (``is_clear_ring``; 0 if none is known) and, once built, its shapely polygon."""

    __slots__ = ("outline", "key", "area", "polygon", "clearance")

    def __init__(self, outline: np.ndarray, area: float | None = None, clearance: float = 0.0) -> None:
        self.outline = outline
        self.key = outline.tobytes()  # the cache holds only while the array is unchanged
        if area is None:
            area = ring_signed_area(np.ascontiguousarray(outline, dtype=np.float64))
        self.area = area
        self.polygon: shapely.Polygon | None = None
        self.clearance = clearance

    def get_polygon(self) -> shapely.Polygon:
        if self.polygon is None:
            self.polygon = outline_polygon(self.outline)
        return self.polygon


def _outline_shape(state: IncrementalState, role: str, outline: np.ndarray) -> _Shape:
    """The cached :class:`_Shape` of ``outline`` if the last step returned this very array."""
    shape = state.shapes.get(role)
    if shape is None or shape.outline is not outline or shape.key != outline.tobytes():
        shape = _Shape(outline)
        state.shapes[role] = shape
    return shape


@dataclass(frozen=True)
class IncrementalImpact:
    """The paper's impact: linear-plastic bodies, moving impact point, Coulomb friction.

    Parameters
    ----------
    mu : float
        Friction coefficient between the bodies, Eq. (5).
    interface_points : int
        Evenly spaced transverse lines of section 2.3, besides those through every corner.
    interface_tolerance : float
        Each step's interface is thinned (Douglas-Peucker) at this fraction of the step's
        crush thickness (crushed area / interface length).
    kept_tolerance : float
        The boundary a cut leaves behind is thinned at this fraction of the crush thickness.
    """

    mu: float = 0.5
    interface_points: int = 16
    interface_tolerance: float = crush.INTERFACE_TOLERANCE
    kept_tolerance: float = crush.KEPT_TOLERANCE
    name: str = "incremental"
    #: e of the unloading law (:mod:`recon.simulation.impact.restitution`); 0 = plastic; or a RestitutionLaw
    #: (e against the closing speed, fixed for each impact at its first contact step)
    restitution: float | RestitutionLaw = 0.0

    @classmethod
    def from_settings(cls, settings: object) -> IncrementalImpact:
        """Build from the scene's ``[impact]`` settings."""
        return cls(mu=float(settings.mu), interface_points=int(settings.interface_points),
                   restitution=unloading.restitution_setting(getattr(settings, "restitution", 0.0)))

    def start(self, a: Participant, b: Participant) -> IncrementalState:
        """Begin an impact."""
        state = IncrementalState()
        if not (crash3.is_paper_spring(a.stiffness) and crash3.is_paper_spring(b.stiffness)):
            state.faces = {}  # chosen at the first overlap
        else:
            state.paper_k = {"a": float(a.stiffness), "b": float(b.stiffness)}
        state.start_outlines = {"a": a.outline, "b": b.outline}
        return state

    def step(self, state: IncrementalState, a: Participant, b: Participant, dt: float) -> ImpactStep:
        """One time step of procedure 2.6."""
        shape_a = _outline_shape(state, "a", a.outline)
        shape_b = _outline_shape(state, "b", b.outline)
        paper = state.faces is None  # the paper's single k per vehicle, Eqs. (6)-(9)
        share_a = crush.crush_share(a.stiffness, b.stiffness) if paper else 0.5
        found = None  # (b_in_a, points, starts): the overlap, once it is needed outside the compiled call
        split = None
        tried = paper and (bool(state.face_names) or not unloading.is_elastic(self.restitution))
        if tried:
            # the overlap, the split (Eq. 9), the impact point and plane (section 2.4, Eq. 11) and the
            # cuts in one compiled call, where the compiled overlap can certify its answer
            status, n_rings, split = crush.overlap_and_split(
                a.outline, b.outline, relative_pose(a.pose, b.pose), relative_pose(b.pose, a.pose),
                shape_a.clearance, shape_b.clearance, MIN_OVERLAP_AREA, DEGENERATE_SINE,
                *self._split_settings(share_a, shape_a, shape_b))
            count_overlap(status)
            if status == CERTIFIED and n_rings == 0:  # Eq. (10): no new crushed area -> the impact ends
                return self._apart_step(state, a, b, dt)
        if split is None:  # the overlap by shapely (or its rings needed for the faces or the CRASH3 share)
            found = overlap_in_a(a, b, shape_a.clearance, shape_b.clearance, shape_a.get_polygon, certify=not tried)
            b_in_a, points, starts = found
            if len(starts) == 1:  # Eq. (10)
                return self._apart_step(state, a, b, dt)
            rings = rings_of(points, starts)
            if not state.face_names and (not paper or unloading.is_elastic(self.restitution)):
                self._choose_faces(state, a, b, rings)
            if not paper:
                share_a = self._crash3_share(state, a, b, rings, b_in_a)
            # a rigid B (an obstacle without stiffness) keeps its outline, and so does a rigid A
            split = crush.crush_step(points, starts, a.outline, b_in_a, b.outline, relative_pose(b.pose, a.pose),
                                     *self._split_settings(share_a, shape_a, shape_b))
        state.total_crushed_area += split.area
        state.crushed_area_a += split.area_1
        state.crushed_area_b += split.area_2
        state.steps += 1
        if paper:
            k = crush.combined_stiffness(a.stiffness, b.stiffness)
            normal_force = k * state.total_crushed_area  # Eqs. (6)-(7)
        else:  # F = A w + B S, common to both (crash3, Eq. 2)
            normal_force = crash3.interface_force(state.total_crushed_area, state.width, state.faces["a"],
                                                  state.faces["b"])

        plane_a = split.plane  # Eq. (11), A's body axes
        plane = plane_a + a.angle
        point_a = (split.point_x, split.point_y)  # section 2.4
        # Eqs. (2)-(5) at the impact point: the sliding velocity, the compliance, the impulse
        hit = crush.step_impulse(point_a, plane, a.pose, a.velocity, a.yaw_rate, a.mass, a.yaw_inertia,
                                 b.pose, b.velocity, b.yaw_rate, b.mass, b.yaw_inertia, normal_force * dt, self.mu,
                                 split.interface_points)
        g_n, j_t, j_n = hit.g_n, hit.j_t, hit.j_n
        compressing = j_n > 0.0 and j_n >= normal_force * dt * (1.0 - 1e-9)
        impulse = np.array((hit.impulse_x, hit.impulse_y))
        if unloading.is_elastic(self.restitution):
            if state.e is None:  # this impact's e, from its closing speed at first contact
                state.e = unloading.restitution_at(self.restitution, g_n)
            state.last_point, state.last_plane = np.array(point_a), plane_a
            j_t, j_n, compressing = self._restitution(state, hit.g_t, g_n, hit.w_tt, hit.w_tn, hit.w_nn, j_t, j_n,
                                                      compressing, normal_force, dt)
            cos_p, sin_p = math.cos(plane), math.sin(plane)
            impulse = j_t * np.array([cos_p, sin_p]) + j_n * np.array([sin_p, -cos_p])

        # the crush each vehicle reports is the area its outline lost: Eq. (9)'s split plus what
        # thinning the outline moved (so that crushed_area always matches outline_final)
        new_a, new_b = shape_a, shape_b
        if split.status_1 != kernels.UNCUT or split.status_2 != kernels.UNCUT:
            overlap = (lambda: found) if found is not None else (lambda: overlap_in_a(a, b, polygon_a=shape_a.get_polygon))
            new_a, new_b = self._cut_shapes(state, a, b, split, shape_a, shape_b, overlap, share_a)
        state.shapes["a"], state.shapes["b"] = new_a, new_b
        lost_a = abs(shape_a.area) - abs(new_a.area)
        lost_b = abs(shape_b.area) - abs(new_b.area)
        p, s = hit.interfaces, split.interface_starts
        return ImpactStep(
            contact=True,
            finished=False,
            impulse=impulse,
            point=np.array((hit.point_x, hit.point_y)),
            plane_angle=plane,
            normal_force=normal_force,
            crushed_area_a=lost_a,
            crushed_area_b=lost_b,
            outline_a=new_a.outline,
            outline_b=new_b.outline,
            approach_speed=g_n,
            interfaces=tuple(p[s[i]:s[i + 1]] for i in range(len(s) - 1)),
            compressing=compressing,
        )

    def _split_settings(self, share_a: float, shape_a: _Shape, shape_b: _Shape) -> tuple:
        """The arguments of ``crush.crush_step`` after the outlines and the transform: A's share of
        the crush (Eq. 9) and the model's resolution, each rigid side left uncut."""
        return (share_a, self.interface_points, self.interface_tolerance, self.kept_tolerance,
                share_a > 0.0, share_a < 1.0, shape_a.area, shape_b.area, OUTLINE_CLEARANCE, MAX_OUTLINE_VERTICES)

    def _apart_step(self, state: IncrementalState, a: Participant, b: Participant, dt: float) -> ImpactStep:
        """A step without overlap: Eq. (10) ends the impact, unless the unloading still pushes."""
        if state.phase == UNLOADING:
            return self._unloading_step(state, a, b, dt)
        return ImpactStep(contact=False, finished=True, impulse=np.zeros(2))

    def _cut_shapes(self, state: IncrementalState, a: Participant, b: Participant, split: crush.CrushStep,
                    shape_a: _Shape, shape_b: _Shape, overlap: Callable[[], tuple], share_a: float,
                    ) -> tuple[_Shape, _Shape]:
        """The outlines ``crush_step`` cut, as shapes; an outline whose splice failed its checks is
        cut by shapely instead (:meth:`_repaired`). ``overlap()``: this step's ``overlap_in_a``."""
        regions = None

        def crushed_parts() -> crush.CrushSplit:  # the crushed regions, for the repair only
            nonlocal regions
            if regions is None:
                b_in_a, points, starts = overlap()
                regions = crush.split_crushed_region(rings_of(points, starts), a.outline, b_in_a, share_a,
                                                     self.interface_points, self.interface_tolerance)
            return regions

        out = []
        for status, outline, area, old, crushed, p, parts in (
                (split.status_1, split.outline_1, split.outline_area_1, shape_a, split.area_1, a,
                 lambda: crushed_parts().regions_1),
                (split.status_2, split.outline_2, split.outline_area_2, shape_b, split.area_2, b,
                 lambda: [a_to_b(r, a, b) for r in crushed_parts().regions_2])):
            if status == kernels.CUT:
                out.append(_Shape(outline, area, OUTLINE_CLEARANCE))
            elif status == kernels.UNCUT:
                out.append(old)
            else:
                repaired = self._repaired(old, parts, crushed, state, p.id)
                out.append(old if repaired is old.outline else _Shape(repaired, clearance=OUTLINE_CLEARANCE))
        return out[0], out[1]

    def _crash3_share(self, state: IncrementalState, a: Participant, b: Participant, rings: list,
                      b_in_a: np.ndarray) -> float:
        """A's share of this step's overlap so that the accumulated areas meet Eq. (2) of crash3.

        Every step widens w to the interface span if it is wider. A share is clipped to [0, 1]:
        crush is never undone.
        """
        areas = [abs(ring_signed_area(np.ascontiguousarray(r, dtype=np.float64))) for r in rings]
        new = float(sum(areas))
        span = 0.0
        for ring in rings:
            alpha, _ = crush.boundary_chains(ring, a.outline, b_in_a)
            span += float(np.hypot(*(alpha[-1] - alpha[0])))
        state.width = max(state.width, span)
        target_a, _ = crash3.crush_shares(state.total_crushed_area + new, state.width, state.faces["a"],
                                          state.faces["b"])
        if new <= 0.0:
            return 0.5
        return min(1.0, max(0.0, (target_a - state.crushed_area_a) / new))

    @staticmethod
    def _choose_faces(state: IncrementalState, a: Participant, b: Participant, rings: list) -> None:
        """Each vehicle's crushed face for this impact: :func:`crash3.face_of` of the first overlap's
        centroid (area-weighted over its polygons), and, with CRASH3 stiffness, that face's A and B."""
        polygons = [outline_polygon(r) for r in rings]
        total = float(sum(p.area for p in polygons))
        if total > 0.0:
            centroid = sum(np.array(p.centroid.coords[0]) * p.area for p in polygons) / total
        else:
            centroid = np.mean([np.asarray(r, dtype=float).mean(axis=0) for r in rings], axis=0)
        for role, p, point in (("a", a, centroid), ("b", b, a_to_b(centroid[None, :], a, b)[0])):
            rigid = crash3.is_paper_spring(p.stiffness) and math.isinf(p.stiffness)
            face = "" if rigid else crash3.face_of(point, state.start_outlines[role])
            state.face_names[role] = face
            if state.faces is not None:
                state.faces[role] = crash3.RIGID if rigid else crash3.coefficients(p.stiffness).face(face)

    def _restitution(self, state: IncrementalState, g_t: float, g_n: float, w_tt: float, w_tn: float,
                     w_nn: float, j_t: float, j_n: float, compressing: bool, normal_force: float,
                     dt: float) -> tuple[float, float, bool]:
        """Poisson's unloading on top of the plastic contact impulse ``(j_t, j_n)`` of a step with overlap.

        Every plastic normal impulse counts into the compression's ``P_c`` and its work into
        ``W_c`` (a moving impact point can start a new approach after the first one has ended).
        From the first step whose plastic impulse no longer acts in full (the approach has ended)
        the spring releases its share of ``e P_c`` on top of the plastic impulse. Returns
        ``(J_t, J_n, compressing)``: while the spring still pushes, the impact owns the bodies
        (``compressing`` stays True, so the tires stay off).
        """
        after = g_n - w_tn * j_t - w_nn * j_n
        state.compression_impulse += j_n
        state.compression_work += unloading.normal_work(j_n, g_n, after)
        state.peak_force = max(state.peak_force, normal_force)
        if state.phase == COMPRESSION and not compressing and state.compression_impulse > 0.0:
            state.phase = UNLOADING
        if state.phase == COMPRESSION:
            return j_t, j_n, compressing
        g_t_mid = g_t - w_tt * j_t - w_tn * j_n
        spring, spring_t = self._spring(state, g_t_mid, after, w_tt, w_tn, w_nn, dt)
        return j_t + spring_t, j_n + spring, compressing or state.phase == UNLOADING

    def _spring(self, state: IncrementalState, g_t: float, g_n: float, w_tt: float, w_tn: float, w_nn: float,
                dt: float) -> tuple[float, float]:
        """The spring's impulse ``(J_n, J_t)`` this step, from the relative velocity ``(g_t, g_n)`` left
        after any plastic impulse: the linear-spring release of the rest of ``e P_c``, within the
        energy budget ``e^2 W_c``. Advances the unloading's state."""
        e = state.e if state.e is not None else unloading.restitution_at(self.restitution, 0.0)
        release = e * state.compression_impulse
        given = state.release  # the spring's impulse so far
        if release <= given * (1.0 + 1e-12):
            state.phase = DONE
            return 0.0, 0.0
        state.phase = UNLOADING
        phase = math.asin(min(1.0, given / release))
        j, _ = unloading.unloading_impulse(release, state.peak_force, phase, dt)
        j = min(j, release - given)
        budget = unloading.unloading_budget(e, state.compression_work) * (1.0 + 1e-9)

        def given_back(jn: float) -> float:  # energy the spring's impulse jn puts into the relative motion
            jt = crush.friction_impulse(g_t, w_tt, w_tn, jn, self.mu)
            return -unloading.normal_work(jn, g_n, g_n - w_tn * jt - w_nn * jn)

        exhausted = False
        if state.unloading_work + given_back(j) > budget:
            lo, hi = 0.0, j
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                if state.unloading_work + given_back(mid) > budget:
                    hi = mid
                else:
                    lo = mid
            j, exhausted = lo, True
        state.unloading_work += given_back(j)
        jt = crush.friction_impulse(g_t, w_tt, w_tn, j, self.mu)
        state.rebound += max(0.0, -(g_n - w_tn * jt - w_nn * j)) * dt
        state.release = given + j
        state.spring_phase = math.asin(min(1.0, state.release / release))
        if exhausted or state.release >= release * (1.0 - 1e-12):
            state.phase = DONE
            if exhausted:  # no more energy to give: the rest of e P_c is forfeited
                state.release = math.inf
        return j, jt

    def _unloading_step(self, state: IncrementalState, a: Participant, b: Participant, dt: float) -> ImpactStep:
        """An unloading step with no overlap: the spring pushes at the last impact point and plane."""
        point = a_to_world(state.last_point[None, :], a)[0]
        plane = state.last_plane + a.angle
        cos_p, sin_p = math.cos(plane), math.sin(plane)
        t = np.array([cos_p, sin_p])
        n = np.array([sin_p, -cos_p])
        r_a, r_b = point - a.position, point - b.position
        g = crush.sliding_velocity(a.velocity, a.yaw_rate, r_a, b.velocity, b.yaw_rate, r_b)
        w_tt, w_tn, w_nn = crush.effective_compliance(a.mass, a.yaw_inertia, r_a, b.mass, b.yaw_inertia, r_b, t, n)
        g_t, g_n = float(g @ t), float(g @ n)
        j_n, j_t = self._spring(state, g_t, g_n, w_tt, w_tn, w_nn, dt)
        return ImpactStep(contact=True, finished=False, impulse=j_t * t + j_n * n, point=point, plane_angle=plane,
                          normal_force=j_n / dt, approach_speed=g_n, compressing=True)

    @staticmethod
    def _repaired(old: _Shape, regions: Callable[[], list], crushed: float, state: IncrementalState,
                  who: str) -> np.ndarray:
        """The outline cut by shapely, where the splice along the interface failed its checks (not a
        simple ring, or not the area Eq. (9) took off): ``old`` minus the crushed parts
        ``regions()`` (body axes), its largest polygon cleared (:func:`clear_outline`) and capped;
        ``old``'s own outline when the cut leaves nothing."""
        state.repairs.append(who)
        cut = old.get_polygon()
        for r in regions():
            if len(r) >= 3:
                cut = cut.difference(shapely.make_valid(outline_polygon(r)))
        parts = polygonal_parts(cut)
        if not parts:
            return old.outline
        out = clear_outline(as_outline(np.asarray(orient(max(parts, key=lambda g: g.area), 1.0).exterior.coords)))
        return old.outline if out is None else _capped(out)


def clear_outline(ring: np.ndarray) -> np.ndarray | None:
    """``ring`` as a shell that stays simple at any pose, or None.

    A cut can leave what GEOS still calls valid but rounding at another pose can make cross: a
    spike folding back along its own edge, or a notch whose tip all but touches the far side.
    Degenerate vertices go first (spikes, straight runs: :func:`clean_ring`); a vertex still
    within :data:`OUTLINE_CLEARANCE` of an edge it is not on is then cured by closing the
    polygon by 20 clearances (a near-touching gap is filled) or, failing that, by opening it as
    much (a sliver thinner than that goes). Either changes the area by no more than that times
    the boundary's length.
    """
    ring = clean_ring(np.ascontiguousarray(ring, dtype=np.float64), DEGENERATE_SINE)
    if len(ring) >= 3 and is_clear_ring(ring, OUTLINE_CLEARANCE):
        return ring
    polygon = shapely.make_valid(outline_polygon(ring))
    d = 20.0 * OUTLINE_CLEARANCE  # (a mitred closing leaves an acute tip about d / 10 from the far side)
    for cured in (polygon.buffer(d, join_style="mitre").buffer(-d, join_style="mitre"),
                  polygon.buffer(-d, join_style="mitre").buffer(d, join_style="mitre")):
        parts = polygonal_parts(cured)
        if not parts:
            continue
        shell = shapely.get_coordinates(orient(max(parts, key=lambda g: g.area), 1.0).exterior)[:-1]
        out = clean_ring(_merge_close(shell, OUTLINE_CLEARANCE), DEGENERATE_SINE)
        if len(out) >= 3 and is_clear_ring(out, OUTLINE_CLEARANCE):
            return out
    return None


def _merge_close(ring: np.ndarray, distance: float) -> np.ndarray:
    """An unclosed ring without the vertices that lie within ``distance`` of the one kept before."""
    kept = [ring[0]]
    for p in ring[1:]:
        if math.hypot(p[0] - kept[-1][0], p[1] - kept[-1][1]) >= distance:
            kept.append(p)
    while len(kept) > 1 and math.hypot(kept[-1][0] - kept[0][0], kept[-1][1] - kept[0][1]) < distance:
        kept.pop()
    return np.ascontiguousarray(kept, dtype=np.float64)


def _capped(outline: np.ndarray) -> np.ndarray:
    """``outline`` with at most :data:`MAX_OUTLINE_VERTICES` vertices (smallest ears cut off)."""
    if len(outline) <= MAX_OUTLINE_VERTICES:
        return outline
    capped = clip_ears(np.ascontiguousarray(outline, dtype=np.float64), MAX_OUTLINE_VERTICES, OUTLINE_CLEARANCE)
    return capped if is_clear_ring(capped, OUTLINE_CLEARANCE) else outline
