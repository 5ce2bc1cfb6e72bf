"""The linear-plastic crush model of Ishikawa's paper, as small pure functions.

Every function takes numbers and arrays (outlines in one common frame) and returns numbers and
arrays; none imports pymunk. Equation numbers refer to the paper in
``shared/seeds/000_79826496474ae428.txt`` ("Two-Dimensional Collisions of Vehicles, Case of
Consideration of Vehicle Movements during Impact").

Sign conventions (recon's, see :mod:`recon.units`): angles CCW from +x, yaw rates CCW positive.
Vehicle 1 is called A and vehicle 2 is called B. The relative velocity ``g`` is that of A with
respect to B at the impact point, so its tangential part is the paper's sliding velocity S
(Eq. 4). The unit normal ``n`` points from A into B; the impulse on B is ``+J``, on A ``-J``.
A positive normal velocity ``g . n > 0`` means the bodies approach.

Crushed region geometry (sections 2.3-2.4): the overlap ("total crushed region") of the two
current outlines has a boundary made of two chains between the crossing points P and Q:
``alpha``, A's boundary lying inside B, and ``beta``, B's boundary lying inside A, both ordered
from P to Q, where P -> Q is the direction of ``alpha`` in the overlap's counter-clockwise
order. The interface is a folded line from P to Q that divides transverse lines between the
chains in the ratio k2 : k1 (Eq. 9): A loses the part between ``alpha`` and the interface,
B the part between the interface and ``beta``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from recon.geometry.kernels import rigid_transform
from recon.geometry.overlap_kernels import overlap
from recon.simulation.impact import crush_kernels as kernels

__all__ = [
    "combined_stiffness",
    "crush_share",
    "boundary_chains",
    "interface_line",
    "impact_plane_angle",
    "impact_point",
    "sliding_velocity",
    "effective_compliance",
    "contact_impulse",
    "friction_impulse",
    "splice_outline",
    "simplify_kept",
    "CrushSplit",
    "split_crushed_region",
    "CrushStep",
    "crush_step",
    "overlap_and_split",
    "StepImpulse",
    "step_impulse",
]


def combined_stiffness(k1: float, k2: float) -> float:
    """Series stiffness ``K = k1 k2 / (k1 + k2)`` of Eq. (6) [N/m^2].

    An infinite stiffness (a rigid obstacle) gives ``K = k`` of the other body.

    >>> combined_stiffness(350e3, 350e3)
    175000.0
    >>> combined_stiffness(2.0, math.inf)
    2.0
    """
    if math.isinf(k1) and math.isinf(k2):
        return math.inf
    if math.isinf(k1):
        return float(k2)
    if math.isinf(k2):
        return float(k1)
    return k1 * k2 / (k1 + k2)


def crush_share(k1: float, k2: float) -> float:
    """Share of the new crushed area that vehicle 1 takes: ``dS1 / dS = k2 / (k1 + k2)``, Eq. (9).

    The stiffer vehicle crushes less. ``k2 = inf`` (rigid B) gives 1: all crush goes to A.

    >>> crush_share(3.0, 1.0)
    0.25
    """
    if math.isinf(k2):
        return 0.5 if math.isinf(k1) else 1.0
    if math.isinf(k1):
        return 0.0
    return k2 / (k1 + k2)


def boundary_chains(ring: np.ndarray, outline_a: np.ndarray, outline_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split the boundary of one overlap polygon into the chains ``alpha`` and ``beta``.

    Parameters
    ----------
    ring : (k, 2) array
        Unclosed counter-clockwise exterior of one polygon of the overlap of A and B.
    outline_a, outline_b : arrays
        The two outlines in the same frame as ``ring``.

    Returns
    -------
    alpha, beta : arrays
        Both from P to Q; ``alpha`` lies on A's boundary (inside B), ``beta`` on B's.
        Each edge of the ring is given to the outline it lies on (nearest by its midpoint).
        Where both ends fall on edges that lie on both (within 1 nm: collinear faces, as the
        sides of two cars of one width in line), those edges are split at their middle, each
        half going with its neighbour on that side, so that P and Q do not depend on rounding. With more than two changes of outline along the
        ring, P and Q are the two change points farthest apart.
    """
    return kernels.boundary_chains(_ring(ring), _ring(outline_a), _ring(outline_b))


def has_shared_edges(ring: np.ndarray, outline_a: np.ndarray, outline_b: np.ndarray) -> bool:
    """Whether :func:`boundary_chains` ends the chains in the middle of edges of the overlap that
    lie on both outlines (collinear faces flush on both sides, within
    ``crush_kernels.SHARED_EDGE_GAP``; see ``crush_kernels.splits_shared_edges``)."""
    owners = kernels.edge_owners(_ring(ring), _ring(outline_a), _ring(outline_b))
    return bool(kernels.splits_shared_edges(owners))


def _ring(points: np.ndarray) -> np.ndarray:
    """``points`` as the kernels take them: a C-contiguous float64 ``(n, 2)`` array."""
    return np.ascontiguousarray(points, dtype=np.float64)


#: Douglas-Peucker tolerance of the interface and of the cut outlines, as a fraction of the
#: step's mean crush thickness (crushed area / interface length): it shrinks with the time step
INTERFACE_TOLERANCE = 0.1
#: the boundary a cut leaves behind loses vertices whose triangle is smaller than the square of
#: this fraction of the crush thickness (see simplify_kept): the trace a sliding corner leaves is
#: a saw-tooth about half a thickness high
KEPT_TOLERANCE = 1.0
#: [m] floors of the two tolerances: a pushing contact that barely moves crushes slivers far
#: thinner than any measurement, and its outlines would otherwise gain vertices every step
MIN_INTERFACE_TOLERANCE = 1e-5
MIN_KEPT_TOLERANCE = 1e-4


_EVEN: dict[int, np.ndarray] = {}


def _even_params(n_points: int) -> np.ndarray:
    """``np.linspace(0, 1, n_points)[1:-1]``, made once per ``n_points`` (read-only)."""
    even = _EVEN.get(n_points)
    if even is None:
        even = np.linspace(0.0, 1.0, max(n_points, 2))[1:-1].copy()
        even.flags.writeable = False
        _EVEN[n_points] = even
    return even


def transverse_lines(alpha: np.ndarray, beta: np.ndarray, n_points: int,
                     tolerance: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
    """The transverse lines of section 2.3 / Fig. 3(c): end points on ``alpha`` and on ``beta``.

    The paper partitions the total crushed region into rectangles by lines across it. Here a
    line runs from every vertex of either chain, and from ``n_points`` evenly spaced points of
    each, to the nearest point of the other chain, so thin regions (every step after the first)
    are cut square across and their corners are kept. Lines are ordered along both chains
    (a line that would cross another is dropped), from P to Q.
    """
    return kernels.transverse_lines(_ring(alpha), _ring(beta), _even_params(n_points), float(tolerance))


def interface_line(alpha: np.ndarray, beta: np.ndarray, share_1: float, n_points: int,
                   tolerance: float = 0.0) -> tuple[np.ndarray, float]:
    """The folded interface between the vehicles, section 2.3 and Fig. 3(c).

    Transverse lines across the region (see :func:`transverse_lines`) are each divided at the
    fraction ``w`` from their ``alpha`` end, and the division points make the folded line. The
    paper divides every line in the ratio k2 : k1 and accepts that Eq. (9) then holds only
    approximately; here ``w`` is solved so that A's part of the region has exactly ``share_1``
    of its area (the shoelace area is quadratic in ``w``), which is Eq. (9) to rounding. Lines
    that a polyline within ``tolerance`` [m] of the full interface does not need (Douglas-Peucker)
    are dropped first.

    Returns
    -------
    interface : (m, 2) array
        From P to Q.
    w : float
        The common division fraction.
    """
    return kernels.interface_line(_ring(alpha), _ring(beta), float(share_1), _even_params(n_points),
                                  float(tolerance))


def impact_plane_angle(interfaces: list[np.ndarray]) -> float:
    """Angle alpha_c of the impact plane [rad, CCW from +x], Eq. (11).

    The length-weighted mean of the gradients beta_j of the interface's segments, each
    segment directed from P to Q. Angles are unwrapped about the longest segment first so that
    the mean never straddles the +-pi cut.
    """
    return float(kernels.impact_plane_angle(*_stacked(interfaces)))


def impact_point(interfaces: list[np.ndarray], centroid_1: np.ndarray, centroid_2: np.ndarray) -> np.ndarray:
    """The impact point of section 2.4.

    The intersection of the interface with the line through the centroids of the two vehicles'
    crushed regions. If that line meets the interface more than once the crossing nearest the
    midpoint of the centroids is taken; if it misses (degenerate slivers), the interface point
    nearest that midpoint.
    """
    (c1x, c1y), (c2x, c2y) = np.asarray(centroid_1, dtype=float).tolist(), np.asarray(centroid_2, dtype=float).tolist()
    return np.array(kernels.impact_point(*_stacked(interfaces), c1x, c1y, c2x, c2y))


def _stacked(lines: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Polylines as the kernels take several: all points in one array, and where each starts."""
    if len(lines) == 1:
        line = _ring(lines[0])
        return line, np.array([0, len(line)])
    return _ring(np.concatenate(lines)), np.concatenate(([0], np.cumsum([len(line) for line in lines])))


def sliding_velocity(
    velocity_1: np.ndarray, yaw_rate_1: float, r_1: np.ndarray,
    velocity_2: np.ndarray, yaw_rate_2: float, r_2: np.ndarray,
) -> np.ndarray:
    """Velocity of vehicle 1 relative to vehicle 2 at the impact point (vector form of Eq. 4).

    ``r_i`` is the vector from vehicle i's CG to the impact point (``-(a_i, b_i)`` of Eq. 3).
    Its component along the impact plane is the paper's S.
    """
    (u1x, u1y), (r1x, r1y) = np.asarray(velocity_1, dtype=float).tolist(), np.asarray(r_1, dtype=float).tolist()
    (u2x, u2y), (r2x, r2y) = np.asarray(velocity_2, dtype=float).tolist(), np.asarray(r_2, dtype=float).tolist()
    return np.array(kernels.sliding_velocity(u1x, u1y, float(yaw_rate_1), r1x, r1y, u2x, u2y, float(yaw_rate_2),
                                             r2x, r2y))


def effective_compliance(
    mass_1: float, inertia_1: float, r_1: np.ndarray,
    mass_2: float, inertia_2: float, r_2: np.ndarray,
    t: np.ndarray, n: np.ndarray,
) -> tuple[float, float, float]:
    """Entries ``(w_tt, w_tn, w_nn)`` of the 2x2 matrix W with ``dg = -W J`` in (t, n) axes.

    This is Eq. (2) solved for the change of the relative velocity at the impact point:
    ``W = (1/m1 + 1/m2) I + r1perp r1perp^T / j1 + r2perp r2perp^T / j2``. Infinite mass or
    inertia (a fixed obstacle) contributes nothing.
    """
    (r1x, r1y), (r2x, r2y) = np.asarray(r_1, dtype=float).tolist(), np.asarray(r_2, dtype=float).tolist()
    (tx, ty), (nx, ny) = np.asarray(t, dtype=float).tolist(), np.asarray(n, dtype=float).tolist()
    return kernels.effective_compliance(float(mass_1), float(inertia_1), r1x, r1y, float(mass_2), float(inertia_2),
                                        r2x, r2y, tx, ty, nx, ny)


def contact_impulse(
    g_t: float, g_n: float, w_tt: float, w_tn: float, w_nn: float, jn_max: float, mu: float,
) -> tuple[float, float]:
    """Impulse ``(J_t, J_n)`` on vehicle 2 in one step: Eqs. (5) and (7) without overshoot.

    The normal impulse is ``F_n dt`` (``jn_max``, Eq. 7), the friction impulse ``mu J_n``
    against the sliding (Eq. 5), with two guards that only act in the step where the paper's
    explicit step would overshoot:

    * friction never reverses the sliding: if ``mu J_n`` would, the tangential impulse is the one
      that brings the sliding to zero (sticking) -- no chatter;
    * the plastic spring does not push the bodies apart: if ``F_n dt`` would turn the approach
      at the impact point into separation, the normal impulse is the one that ends the approach
      (perfectly plastic unloading, the limit of the paper's scheme as dt -> 0): ``J_n`` with
      ``g_n' = 0`` on the branch of Coulomb's law that is consistent (sticking, or sliding either
      way), else by bisection.

    With both guards the post-step velocities satisfy ``J_n g_n' >= 0`` and ``J_t g_t' >= 0``,
    so the kinetic energy can only decrease in a step.
    """
    return kernels.contact_impulse(float(g_t), float(g_n), float(w_tt), float(w_tn), float(w_nn), float(jn_max),
                                   float(mu))


def friction_impulse(g_t: float, w_tt: float, w_tn: float, jn: float, mu: float) -> float:
    """Tangential impulse ``J_t`` that goes with a normal impulse ``jn``: Coulomb, Eq. (5).

    ``mu jn`` against the sliding, or less if that would reverse it: then the impulse that
    brings the sliding to zero (sticking).
    """
    return kernels.friction_impulse(float(g_t), float(w_tt), float(w_tn), float(jn), float(mu))


def overlap_and_split(outline_1: np.ndarray, outline_2: np.ndarray, to_1: tuple[float, float, float, float],
                      to_2: tuple[float, float, float, float], clear_1: float, clear_2: float, min_area: float,
                      clean_sine: float, share_1: float, n_points: int, relative_tolerance: float,
                      kept_tolerance: float, cut_1: bool, cut_2: bool, area_1: float, area_2: float, clearance: float,
                      max_vertices: int) -> tuple[int, int, CrushStep | None]:
    """The overlap of the two outlines and, where the compiled overlap certifies it, :func:`crush_step`
    of it: ``(status, number of overlap polygons, the step or None)``. Three compiled calls (B's
    outline to A's axes, ``overlap_kernels.overlap``, ``crush_kernels.crush_step``), not one
    kernel that joins them: such a kernel would compile the overlap and the split over again in
    the worker that compiles it (``recon.simulation.compiled``), 8-10 s of the first run, for
    about 2 us a step.

    ``to_1`` takes vehicle 2's body axes to vehicle 1's, ``to_2`` back; ``status`` is
    ``recon.geometry.overlap_kernels.CERTIFIED`` or the reason the kernel refused (then the
    caller finds the overlap with shapely and calls :func:`crush_step`). Otherwise as
    :func:`crush_step`, which this is to the bit once the overlap is found.
    """
    c, s, tx, ty = to_1
    outline_1 = _ring(outline_1)
    outline_2 = _ring(outline_2)
    b_in_a = rigid_transform(outline_2, c, s, tx, ty)
    status, points, starts = overlap(outline_1, b_in_a, float(min_area), float(clean_sine), float(clear_1),
                                     float(clear_2))
    n_rings = len(starts) - 1
    if status != 0 or n_rings == 0:
        return status, n_rings, None
    c, s, tx, ty = to_2
    return status, n_rings, CrushStep._make(kernels.crush_step(
        points, starts, outline_1, b_in_a, outline_2, float(c), float(s), float(tx), float(ty), float(share_1),
        _even_params(n_points), float(relative_tolerance), MIN_INTERFACE_TOLERANCE, float(kept_tolerance),
        MIN_KEPT_TOLERANCE, bool(cut_1), bool(cut_2), float(area_1), float(area_2), float(clearance),
        int(max_vertices)))


class StepImpulse(NamedTuple):
    """A step's impulse at its impact point (:func:`step_impulse`), global frame."""

    point_x: float  #: [m] the impact point
    point_y: float
    g_t: float  #: [m/s] sliding velocity S (Eq. 4) before the impulse
    g_n: float  #: [m/s] normal approach speed before the impulse
    w_tt: float  #: compliance W (:func:`effective_compliance`)
    w_tn: float
    w_nn: float
    j_t: float  #: [N s] tangential impulse on vehicle 2
    j_n: float  #: [N s] normal impulse on vehicle 2
    impulse_x: float  #: [N s] ``j_t t + j_n n``
    impulse_y: float
    interfaces: np.ndarray  #: the step's packed interfaces in the global frame


def step_impulse(point_1: tuple[float, float], plane: float, pose_1: tuple, velocity_1: np.ndarray,
                 yaw_rate_1: float, mass_1: float, inertia_1: float, pose_2: tuple, velocity_2: np.ndarray,
                 yaw_rate_2: float, mass_2: float, inertia_2: float, jn_max: float, mu: float,
                 interfaces_1: np.ndarray) -> StepImpulse:
    """Steps (3)-(5) of procedure 2.6 at one impact point, compiled: the point ``point_1`` (vehicle
    1's body axes) in the global frame, the plane ``plane`` [rad, global] as ``t = (cos, sin)`` and
    ``n = (sin, -cos)`` (from 1 into 2), :func:`sliding_velocity` and :func:`effective_compliance`
    there and :func:`contact_impulse` with ``jn_max = F_n dt``; and the interfaces (vehicle 1's body
    axes, packed) in the global frame. ``pose = ((x, y), heading)``."""
    (p1, angle_1), (p2, _) = pose_1, pose_2
    (ax, ay), (bx, by) = np.asarray(p1, dtype=float).tolist(), np.asarray(p2, dtype=float).tolist()
    (avx, avy), (bvx, bvy) = np.asarray(velocity_1, dtype=float).tolist(), np.asarray(velocity_2, dtype=float).tolist()
    return StepImpulse._make(kernels.step_impulse(
        float(point_1[0]), float(point_1[1]), float(plane), float(angle_1), ax, ay, avx, avy, float(yaw_rate_1),
        float(mass_1), float(inertia_1), bx, by, bvx, bvy, float(yaw_rate_2), float(mass_2), float(inertia_2),
        float(jn_max), float(mu), _ring(interfaces_1)))


def splice_outline(outline: np.ndarray, start: np.ndarray, end: np.ndarray,
                   new_boundary: np.ndarray) -> tuple[np.ndarray, int]:
    """Replace the counter-clockwise boundary of ``outline`` from ``end`` to ``start`` by a polyline.

    ``start`` and ``end`` lie on the outline's edges (a point off it is taken at its nearest
    outline point). The kept boundary runs counter-clockwise from ``start`` to ``end``;
    ``new_boundary`` runs from ``end`` back to ``start`` (its own end points are dropped,
    ``start`` and ``end`` are inserted once). This cuts the crushed part off a vehicle in plan
    view (its outline is permanently cut back: the body is plastic).

    Returns
    -------
    ring : (m, 2) array
        The new outline.
    n_kept : int
        ``ring[:n_kept]`` is the kept boundary, from ``start`` to ``end``.
    """
    ring, n_kept = kernels.splice(_ring(outline), _point(start), _point(end), _ring(new_boundary))
    return ring, int(n_kept)


def _point(p: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(p, dtype=np.float64).reshape(2)


def simplify_kept(ring: np.ndarray, n_kept: int, tolerance: float) -> np.ndarray:
    """Thin ``ring[:n_kept]`` (its ends fixed) by area, the rest of the ring untouched.

    Visvalingam-Whyatt style: a vertex goes when the triangle it makes with its neighbours has
    an area below ``tolerance**2`` [m^2]. Used on the boundary a cut leaves, this removes the
    saw-tooth trace of a sliding corner (teeth about half a crush thickness high and one or two
    long, so their triangles are below a thickness squared) and keeps real corners, whose
    neighbours are far away -- unlike a distance tolerance (Douglas-Peucker), which would shave
    a fresh dent's corner as soon as the dent is shallower than the tolerance. At most eight
    passes, never two neighbours in one pass.

    ``ring`` itself is returned when nothing goes.
    """
    return kernels.simplify_kept(_ring(ring), int(n_kept), float(tolerance))


@dataclass(frozen=True)
class CrushSplit:
    """The division of one step's total crushed region between the vehicles (sections 2.3-2.4)."""

    area: float  #: [m^2] total crushed area of the step, Delta S_i
    area_1: float  #: [m^2] vehicle 1's part, Delta S_1i
    area_2: float  #: [m^2] vehicle 2's part, Delta S_2i
    interfaces: list  #: one (n, 2) array per overlap polygon, each from P to Q
    centroid_1: np.ndarray  #: centroid of vehicle 1's crushed part
    centroid_2: np.ndarray  #: centroid of vehicle 2's crushed part
    regions_1: list  #: rings of vehicle 1's crushed parts
    regions_2: list  #: rings of vehicle 2's crushed parts
    tolerances: list  #: [m] crush thickness (area / length) of each overlap polygon


def split_crushed_region(
    overlap_rings: list[np.ndarray], outline_a: np.ndarray, outline_b: np.ndarray,
    share_1: float, n_points: int, relative_tolerance: float | None = None,
) -> CrushSplit:
    """Divide the overlap polygons between the vehicles by the folded interface, Eq. (9).

    Each polygon's chains (:func:`boundary_chains`), its crush thickness (area over the longer
    chain's length) and its interface (:func:`interface_line`, thinned at
    ``relative_tolerance`` -- default :data:`INTERFACE_TOLERANCE` -- times that thickness, at
    least :data:`MIN_INTERFACE_TOLERANCE`). The parts' centroids are area-weighted over the
    polygons.
    """
    if relative_tolerance is None:
        relative_tolerance = INTERFACE_TOLERANCE
    outline_a, outline_b = _ring(outline_a), _ring(outline_b)
    even = _even_params(n_points)
    interfaces, reg1, reg2, tolerances, flat1, flat2 = [], [], [], [], [], []
    a1 = a2 = 0.0
    m1 = [0.0, 0.0]  # area moments of the crushed parts
    m2 = [0.0, 0.0]
    for ring in overlap_rings:
        inter, r1, r2, s1, s2, c1x, c1y, c2x, c2y, thickness = kernels.split_ring(
            _ring(ring), outline_a, outline_b, float(share_1), even, float(relative_tolerance),
            MIN_INTERFACE_TOLERANCE)
        interfaces.append(inter)
        reg1.append(r1)
        reg2.append(r2)
        tolerances.append(thickness)
        flat1.append((c1x, c1y))
        flat2.append((c2x, c2y))
        m1[0] += s1 * c1x
        m1[1] += s1 * c1y
        m2[0] += s2 * c2x
        m2[1] += s2 * c2y
        a1 += s1
        a2 += s2
    # a part with no area anywhere (a rigid body's) takes the mean of its per-polygon centroids
    c1 = np.array([m1[0] / a1, m1[1] / a1]) if a1 > 0.0 else np.mean(flat1, axis=0)
    c2 = np.array([m2[0] / a2, m2[1] / a2]) if a2 > 0.0 else np.mean(flat2, axis=0)
    return CrushSplit(a1 + a2, a1, a2, interfaces, c1, c2, reg1, reg2, tolerances)


class CrushStep(NamedTuple):
    """One step's crush geometry (:func:`crush_step`), in A's body axes."""

    area: float  #: [m^2] total crushed area of the step, Delta S_i
    area_1: float  #: [m^2] vehicle 1's part, Delta S_1i
    area_2: float  #: [m^2] vehicle 2's part, Delta S_2i
    centroid_1x: float  #: [m] centroid of vehicle 1's crushed part
    centroid_1y: float
    centroid_2x: float  #: [m] centroid of vehicle 2's crushed part
    centroid_2y: float
    interface_points: np.ndarray  #: every overlap polygon's interface (P to Q), packed
    interface_starts: np.ndarray  #: interface ``i`` is ``interface_points[starts[i]:starts[i + 1]]``
    plane: float  #: [rad] the impact plane alpha_c, Eq. (11)
    point_x: float  #: [m] the impact point, section 2.4
    point_y: float
    status_1: int  #: what became of outline 1: ``crush_kernels.CUT``, ``REPAIR`` or ``UNCUT``
    outline_1: np.ndarray  #: outline 1 cut (CUT), spliced but failing its checks (REPAIR), or as it was
    outline_area_1: float  #: [m^2] signed area of ``outline_1``
    status_2: int
    outline_2: np.ndarray  #: outline 2, in its own body axes
    outline_area_2: float

    def interfaces(self) -> list[np.ndarray]:
        """The interfaces as a list (views)."""
        p, s = self.interface_points, self.interface_starts
        return [p[s[i]:s[i + 1]] for i in range(len(s) - 1)]


def crush_step(points: np.ndarray, starts: np.ndarray, outline_1: np.ndarray, outline_2_in_1: np.ndarray,
               outline_2: np.ndarray, to_2: tuple[float, float, float, float], share_1: float, n_points: int,
               relative_tolerance: float, kept_tolerance: float, cut_1: bool, cut_2: bool, area_1: float,
               area_2: float, clearance: float, max_vertices: int) -> CrushStep:
    """One step of sections 2.3-2.4 end to end, compiled: the split, the impact point and plane,
    and each vehicle's crushed part cut off its outline.

    The overlap rings are ``points[starts[i]:starts[i + 1]]`` in vehicle 1's body axes, where
    ``outline_2_in_1`` is vehicle 2's outline; ``to_2 = (cos, sin, tx, ty)`` takes those axes to
    vehicle 2's own (:func:`recon.geometry.kernels.rigid_transform`). It is, to the bit,
    :func:`split_crushed_region` (thinned at ``relative_tolerance`` of each polygon's crush
    thickness), :func:`impact_plane_angle` and :func:`impact_point` of its interfaces, then per
    vehicle (``cut_1`` / ``cut_2``: a rigid side is not cut) :func:`splice_outline` along each
    interface, accepted if the result is a ring clear by ``clearance`` that lost exactly that
    vehicle's part of ``area_1`` / ``area_2`` (the outlines' signed areas), its kept boundary
    thinned by :func:`simplify_kept` at ``kept_tolerance`` times the thinnest crush (at least
    :data:`MIN_KEPT_TOLERANCE`) and at most ``max_vertices`` vertices (smallest ears clipped), each
    where the outline stays clear. An outline whose splice fails its checks comes back with the
    status ``REPAIR`` (the caller cuts it another way).
    """
    c, s, tx, ty = to_2
    return CrushStep._make(kernels.crush_step(
        _ring(points), starts, _ring(outline_1), _ring(outline_2_in_1), _ring(outline_2), float(c), float(s),
        float(tx), float(ty), float(share_1), _even_params(n_points), float(relative_tolerance),
        MIN_INTERFACE_TOLERANCE, float(kept_tolerance), MIN_KEPT_TOLERANCE, bool(cut_1), bool(cut_2),
        float(area_1), float(area_2), float(clearance), int(max_vertices)))
