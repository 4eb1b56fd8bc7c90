"""Dense polydisperse sphere packings of a cylinder, bonded for DEM rock samples.

Gap filling by fitting, in the spirit of GenGeo's InsertGenerator3D.  A few
spheres of radius ``r_max`` are dropped at random; then, a batch at a time,
random trial points are drawn and each gets the sphere touching its four nearest
objects (spheres by surface distance, the cylinder wall, the base, the top),
solved in closed form with the wall flattened to its tangent plane and then
Newton-polished against the true wall.  A fit above ``r_max`` becomes an
``r_max`` sphere touching the nearest three objects; where even that is
impossible (open space) a sphere of random radius is pushed against the nearest
object.  A fit is kept if its radius lies in [r_min, r_max] and it overlaps
nothing, so big gaps take big spheres first and later ones fill ever smaller
pores.  Packing ends after ``max_failed_tries`` rejected trials in a row.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy.spatial import cKDTree

SPHERE, CYLINDER_WALL, BASE, TOP = range(4)
# Fits are exact to round-off, so anything beyond this is a real overlap.
OVERLAP_TOLERANCE = 1e-9
CONTAINMENT_TOLERANCE = 1e-12
NEWTON_ITERATIONS = 40
# Spheres whose centres are nearest a trial point; the four nearest surfaces
# are almost always among them.
NEIGHBOURS_FOR_FIT = 12
NEIGHBOURS_FOR_OVERLAP = 16


@dataclass(frozen=True)
class Packing:
    """Spheres packed into the cylinder 0 <= z <= height, sqrt(x^2 + y^2) <= cylinder_radius."""

    positions: np.ndarray  # (N, 3) m; cylinder axis = z, base at z = 0, axis at x = y = 0
    radii: np.ndarray  # (N,) m
    cylinder_radius: float  # m
    height: float  # m

    def solid_fraction(self) -> float:
        """Volume of the spheres over the volume of the cylinder."""
        sphere_volume = 4.0 / 3.0 * np.pi * np.sum(self.radii**3)
        return float(sphere_volume / (np.pi * self.cylinder_radius**2 * self.height))


class _Objects(NamedTuple):
    """Per trial, the objects a sphere is fitted to (shape (B, k) or (B, k, 3))."""

    kinds: np.ndarray
    centres: np.ndarray
    radii: np.ndarray

    def take(self, selection) -> _Objects:
        return _Objects(self.kinds[selection], self.centres[selection], self.radii[selection])


def require_positive(name: str, value: float) -> None:
    if not value > 0:
        raise ValueError(f"{name} must be positive, got {value!r}")


def _clearances(points, objects: _Objects, cylinder_radius, height):
    """Signed clearance of each trial point from each of its objects, and its gradient."""
    offsets = points[:, None, :] - objects.centres
    centre_distances = np.linalg.norm(offsets, axis=-1)
    axial_distances = np.hypot(points[:, 0], points[:, 1])[:, None]
    kinds = objects.kinds
    clearance = np.select(
        [kinds == SPHERE, kinds == CYLINDER_WALL, kinds == BASE],
        [centre_distances - objects.radii, cylinder_radius - axial_distances, points[:, None, 2]],
        height - points[:, None, 2],
    )
    gradient = np.zeros(offsets.shape)
    is_sphere = kinds == SPHERE
    gradient[is_sphere] = (offsets / np.maximum(centre_distances, 1e-300)[..., None])[is_sphere]
    outward = np.zeros_like(points)
    outward[:, :2] = points[:, :2] / np.maximum(axial_distances, 1e-300)
    is_wall = kinds == CYLINDER_WALL
    gradient[is_wall] = -np.broadcast_to(outward[:, None, :], offsets.shape)[is_wall]
    gradient[kinds == BASE] = (0.0, 0.0, 1.0)
    gradient[kinds == TOP] = (0.0, 0.0, -1.0)
    return clearance, gradient


def _polish(starts, radii, objects: _Objects, cylinder_radius, height, max_step):
    """Newton-refine spheres so they touch every object exactly, the curved wall included.

    With four objects per trial the radius is unknown too; with three it is
    held at ``radii``.  Returns centres, radii and a mask of converged fits.
    """
    count, n_objects = objects.kinds.shape
    free_radius = n_objects == 4
    centres, radii = starts.copy(), radii.copy()
    converged = np.zeros(count, dtype=bool)
    active = np.arange(count)
    for _ in range(NEWTON_ITERATIONS):
        clearance, gradient = _clearances(
            centres[active], objects.take(active), cylinder_radius, height
        )
        residual = clearance - radii[active, None]
        done = np.max(np.abs(residual), axis=1) <= 1e-13 * cylinder_radius
        converged[active[done]] = True
        active, residual, jacobian = active[~done], residual[~done], gradient[~done]
        if not len(active):
            break
        if free_radius:
            jacobian = np.concatenate([jacobian, -np.ones((len(active), 4, 1))], axis=2)
        # Degenerate configurations (e.g. collinear centres) have no unique fit.
        singular = np.abs(np.linalg.det(jacobian)) < 1e-10
        jacobian[singular] = np.eye(n_objects)
        step = np.linalg.solve(jacobian, -residual[..., None])[..., 0]
        step[singular] = np.nan
        # The start is close, so a long stride means Newton is lost, not slow.
        stride = np.linalg.norm(step[:, :3], axis=1)
        step *= np.minimum(1.0, max_step / np.maximum(stride, 1e-300))[:, None]
        centres[active] += step[:, :3]
        if free_radius:
            radii[active] += step[:, 3]
        active = active[np.isfinite(step).all(axis=1)]
    return centres, radii, converged


def _fit_with_flat_wall(points, objects: _Objects, fixed_radius, cylinder_radius, height):
    """Closed-form tangent spheres, the cylinder wall taken as its tangent plane at each point.

    Each sphere's tangency equation minus that of the nearest sphere is linear in
    (centre, radius), as are the planes'; their solutions form a line, which meets
    the nearest sphere's equation in at most two points.  The one nearer the
    trial point wins.  ``fixed_radius`` None means the radius is unknown.
    """
    count, n_objects = objects.kinds.shape
    rows_index = np.arange(count)
    kinds = objects.kinds
    is_sphere = kinds == SPHERE
    reference = np.argmax(is_sphere, axis=1)
    reference_centre = objects.centres[rows_index, reference]
    reference_radius = objects.radii[rows_index, reference]

    normals = np.zeros(objects.centres.shape)
    offsets = np.zeros(kinds.shape)
    axial_distances = np.maximum(np.hypot(points[:, 0], points[:, 1]), 1e-300)
    towards_axis = -points[:, :2] / axial_distances[:, None]
    is_wall = kinds == CYLINDER_WALL
    normals[is_wall, :2] = np.broadcast_to(towards_axis[:, None, :], (count, n_objects, 2))[is_wall]
    offsets[is_wall] = -cylinder_radius
    normals[kinds == BASE] = (0.0, 0.0, 1.0)
    normals[kinds == TOP] = (0.0, 0.0, -1.0)
    offsets[kinds == TOP] = -height

    # Rows of A (x, y, z, r) = b: planes n.x - r = offset, spheres relative to the reference.
    sphere_rows = np.concatenate(
        [
            2 * (objects.centres - reference_centre[:, None, :]),
            2 * (objects.radii - reference_radius[:, None])[..., None],
        ],
        axis=2,
    )
    sphere_rhs = (
        np.sum(objects.centres**2, axis=2)
        - np.sum(reference_centre**2, axis=1)[:, None]
        - objects.radii**2
        + reference_radius[:, None] ** 2
    )
    plane_rows = np.concatenate([normals, -np.ones(kinds.shape + (1,))], axis=2)
    matrix = np.where(is_sphere[..., None], sphere_rows, plane_rows)
    rhs = np.where(is_sphere, sphere_rhs, offsets)
    others = np.arange(n_objects)[None, :] != reference[:, None]
    matrix = matrix[others].reshape(count, n_objects - 1, 4)
    rhs = rhs[others].reshape(count, n_objects - 1)
    if fixed_radius is not None:
        rhs = rhs - matrix[..., 3] * fixed_radius
        matrix = matrix[..., :3]
    # Rows mix lengths and pure numbers; unit rows keep the solve well conditioned.
    row_norms = np.linalg.norm(matrix, axis=2)
    matrix, rhs = matrix / row_norms[..., None], rhs / row_norms
    n_rows = n_objects - 1

    gram = matrix @ matrix.transpose(0, 2, 1)
    well_posed = is_sphere.any(axis=1) & (np.abs(np.linalg.det(gram)) > 1e-12)
    gram[~well_posed] = np.eye(n_rows)
    particular = (matrix.transpose(0, 2, 1) @ np.linalg.solve(gram, rhs[..., None]))[..., 0]
    # The line's direction spans the null space: signed minors of the matrix.
    direction = np.stack(
        [
            (-1) ** column * np.linalg.det(np.delete(matrix, column, axis=2))
            for column in range(n_rows + 1)
        ],
        axis=1,
    )
    direction /= np.maximum(np.linalg.norm(direction, axis=1), 1e-300)[:, None]

    if fixed_radius is None:
        start_radius, radius_rate = particular[:, 3], direction[:, 3]
    else:
        start_radius, radius_rate = np.full(count, float(fixed_radius)), np.zeros(count)
    offset = particular[:, :3] - reference_centre
    reach = start_radius + reference_radius
    a = np.sum(direction[:, :3] ** 2, axis=1) - radius_rate**2
    b = 2 * (np.sum(offset * direction[:, :3], axis=1) - reach * radius_rate)
    c = np.sum(offset**2, axis=1) - reach**2
    discriminant = b**2 - 4 * a * c
    well_posed &= discriminant >= 0
    with np.errstate(divide="ignore", invalid="ignore"):
        # Cancellation-free roots; a vanishing ``a`` just sends one root to infinity.
        half_sum = -0.5 * (b + np.copysign(np.sqrt(np.maximum(discriminant, 0.0)), b))
        roots = np.stack([half_sum / a, c / half_sum], axis=1)
        centres = particular[:, None, :3] + roots[..., None] * direction[:, None, :3]
        radii = start_radius[:, None] + roots * radius_rate[:, None]
    distance_to_point = np.linalg.norm(centres - points[:, None, :], axis=2)
    usable = np.isfinite(distance_to_point) & (radii > 0)
    distance_to_point[~usable] = np.inf
    choice = np.argmin(distance_to_point, axis=1)
    found = well_posed & usable[rows_index, choice]
    return centres[rows_index, choice], radii[rows_index, choice], found


class _Packer:
    """Mutable state of one packing run."""

    def __init__(self, cylinder_radius, height, r_min, r_max, rng):
        self.cylinder_radius, self.height = cylinder_radius, height
        self.r_min, self.r_max = r_min, r_max
        self.rng = rng
        self.centres = np.empty((0, 3))
        self.radii = np.empty(0)
        self.tree = cKDTree(self.centres)

    def add(self, centres, radii):
        self.centres = np.concatenate([self.centres, centres])
        self.radii = np.concatenate([self.radii, radii])
        self.tree = cKDTree(self.centres)

    def random_points(self, count, margin):
        """Uniform points in the cylinder shrunk by ``margin``."""
        radial = (self.cylinder_radius - margin) * np.sqrt(self.rng.random(count))
        angle = 2 * np.pi * self.rng.random(count)
        axial = margin + (self.height - 2 * margin) * self.rng.random(count)
        return np.column_stack([radial * np.cos(angle), radial * np.sin(angle), axial])

    def seed(self, count, max_attempts):
        """Drop up to ``count`` non-overlapping spheres of radius r_max at random."""
        centres = []
        for point in self.random_points(max_attempts, self.r_max):
            if all(np.linalg.norm(point - other) >= 2 * self.r_max for other in centres):
                centres.append(point)
            if len(centres) == count:
                break
        self.add(np.array(centres), np.full(len(centres), self.r_max))

    def nearest_objects(self, points) -> _Objects:
        """The four objects whose surfaces are nearest each point, nearest first."""
        count = len(points)
        k = min(NEIGHBOURS_FOR_FIT, len(self.radii))
        _, neighbours = self.tree.query(points, k=k)
        neighbours = neighbours.reshape(count, k)
        sphere_clearance = (
            np.linalg.norm(points[:, None, :] - self.centres[neighbours], axis=-1)
            - self.radii[neighbours]
        )
        wall_clearance = np.column_stack(
            [
                self.cylinder_radius - np.hypot(points[:, 0], points[:, 1]),
                points[:, 2],
                self.height - points[:, 2],
            ]
        )
        clearance = np.concatenate([sphere_clearance, wall_clearance], axis=1)
        kinds = np.concatenate(
            [np.full((count, k), SPHERE), np.tile([CYLINDER_WALL, BASE, TOP], (count, 1))], axis=1
        )
        indices = np.concatenate([neighbours, np.zeros((count, 3), dtype=int)], axis=1)
        order = np.argsort(clearance, axis=1, kind="stable")[:, :4]
        kinds = np.take_along_axis(kinds, order, axis=1)
        indices = np.take_along_axis(indices, order, axis=1)
        radii = np.where(kinds == SPHERE, self.radii[indices], 0.0)
        return _Objects(kinds, self.centres[indices], radii)

    def fits_without_overlap(self, centres, radii):
        """Mask of candidate spheres inside the cylinder and clear of every placed sphere."""
        tolerance = CONTAINMENT_TOLERANCE
        inside = (
            (
                np.hypot(centres[:, 0], centres[:, 1]) + radii
                <= self.cylinder_radius * (1 + tolerance)
            )
            & (centres[:, 2] - radii >= -tolerance * self.height)
            & (centres[:, 2] + radii <= self.height * (1 + tolerance))
        )
        k = min(NEIGHBOURS_FOR_OVERLAP, len(self.radii))
        distances, neighbours = self.tree.query(centres, k=k)
        distances, neighbours = distances.reshape(-1, k), neighbours.reshape(-1, k)
        overlap = self.radii[neighbours] + radii[:, None] - distances
        allowed = OVERLAP_TOLERANCE * np.minimum(self.radii[neighbours], radii[:, None])
        clear = inside & np.all(overlap <= allowed, axis=1)
        # A sphere beyond the k nearest centres can still overlap if it is big enough.
        unsure = np.flatnonzero(clear & (distances[:, -1] < radii + self.r_max))
        for candidate in unsure:
            others = self.tree.query_ball_point(centres[candidate], radii[candidate] + self.r_max)
            clear[candidate] = _clear_of(
                centres[candidate], radii[candidate], self.centres[others], self.radii[others]
            )
        return clear

    def fit(self, points, objects: _Objects, fixed_radius=None):
        """Spheres touching each trial's objects; also flags fits that came out above r_max."""
        geometry = (self.cylinder_radius, self.height)
        centres, radii, found = _fit_with_flat_wall(points, objects, fixed_radius, *geometry)
        # The flat wall shifts radii a little, so polish everything near the range.
        near_range = found & (radii >= self.r_min * (1 - 1e-3)) & (radii <= self.r_max * (1 + 1e-3))
        centres[near_range], radii[near_range], found[near_range] = _polish(
            centres[near_range], radii[near_range], objects.take(near_range), *geometry, self.r_max
        )
        too_big = found & (radii > self.r_max)
        found &= near_range & (radii >= self.r_min) & (radii <= self.r_max)
        return centres, radii, found, too_big

    def try_batch(self, count):
        """Fit ``count`` trial spheres; return the kept ones and the index of each in the batch."""
        points = self.random_points(count, 0.0)
        objects = self.nearest_objects(points)
        centres, radii, found, too_big = self.fit(points, objects)
        # A gap too big for one r_max sphere gets an r_max sphere touching three objects.
        if too_big.any():
            centres[too_big], radii[too_big], found[too_big], _ = self.fit(
                points[too_big], objects.take((too_big, slice(0, 3))), self.r_max
            )
        # Open space, where no such sphere exists either, grows by spheres of random
        # radius pushed against the nearest sphere (never a bare wall, so every
        # particle gets bonded), which also spreads the sizes.
        lonely = too_big & ~found
        nearest_sphere = np.argmax(objects.kinds[lonely] == SPHERE, axis=1)[:, None]
        clearance, gradient = _clearances(
            points[lonely],
            objects.take(lonely).take((np.arange(lonely.sum())[:, None], nearest_sphere)),
            self.cylinder_radius,
            self.height,
        )
        radii[lonely] = self.rng.uniform(self.r_min, self.r_max, lonely.sum())
        centres[lonely] = points[lonely] - (clearance - radii[lonely, None]) * gradient[:, 0]
        found[lonely] = True
        candidates = np.flatnonzero(found)
        candidates = candidates[self.fits_without_overlap(centres[candidates], radii[candidates])]
        # Trials of one batch saw the same packing, so they may collide with each other.
        kept = []
        for candidate in candidates:
            if _clear_of(centres[candidate], radii[candidate], centres[kept], radii[kept]):
                kept.append(candidate)
        kept = np.array(kept, dtype=int)
        return centres[kept], radii[kept], kept


def _clear_of(centre, radius, other_centres, other_radii) -> bool:
    """Whether one sphere overlaps none of the others beyond round-off."""
    gaps = np.linalg.norm(other_centres - centre, axis=1) - other_radii - radius
    return bool(np.all(gaps >= -OVERLAP_TOLERANCE * np.minimum(other_radii, radius)))


def pack_cylinder(
    cylinder_radius: float,
    height: float,
    r_min: float,
    r_max: float,
    seed: int,
    *,
    max_failed_tries: int = 2000,
    seed_spheres: int = 4,
    batch_size: int = 256,
) -> Packing:
    """Pack spheres densely into the cylinder 0 <= z <= height, x^2 + y^2 <= radius^2.

    Parameters
    ----------
    cylinder_radius, height : float
        The cylinder (m).
    r_min, r_max : float
        The range of sphere radii (m); ``r_max`` must fit the cylinder.
    seed : int
        Seed of the random trial points: the result depends only on the arguments.
    max_failed_tries : int
        Consecutive rejected trials that end the packing.
    seed_spheres : int
        Spheres of radius ``r_max`` dropped at random before the gap filling.
    batch_size : int
        Trials fitted at once.

    Returns
    -------
    Packing
        Centres (m, shape (N, 3)) and radii (m, shape (N,)) of the spheres,
        which overlap nothing beyond round-off and lie inside the cylinder.
    """
    for name, value in [
        ("cylinder_radius", cylinder_radius),
        ("height", height),
        ("r_min", r_min),
        ("r_max", r_max),
        ("max_failed_tries", max_failed_tries),
        ("seed_spheres", seed_spheres),
        ("batch_size", batch_size),
    ]:
        require_positive(name, value)
    if r_min > r_max:
        raise ValueError(f"radius range inverted: r_min {r_min!r} > r_max {r_max!r}")
    if r_max > cylinder_radius or 2 * r_max > height:
        raise ValueError(
            f"r_max {r_max!r} too large for a cylinder of radius "
            f"{cylinder_radius!r} and height {height!r}"
        )
    packer = _Packer(
        float(cylinder_radius),
        float(height),
        float(r_min),
        float(r_max),
        np.random.default_rng(seed),
    )
    packer.seed(seed_spheres, max_attempts=100 * seed_spheres)
    failed_in_a_row = 0
    while failed_in_a_row < max_failed_tries:
        centres, radii, kept = packer.try_batch(batch_size)
        if len(kept):
            packer.add(centres, radii)
            failed_in_a_row = batch_size - 1 - kept[-1]
        else:
            failed_in_a_row += batch_size
    return Packing(packer.centres, packer.radii, float(cylinder_radius), float(height))
