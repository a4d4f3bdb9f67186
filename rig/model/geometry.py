"""Sheet-metal parts of the article as triangle meshes (trimesh), in their body frames.

Every body frame is aligned with the world (x forward, y left, z up) so left and right parts
mirror in y. The meshes carry the geometry used for rendering and, with the steel density,
for the parts' mass properties (MuJoCo integrates the closed meshes: ``inertia="exact"``).
"""

from __future__ import annotations

import functools
import io

import numpy as np
import trimesh


def _reused(fn):
    """Memoise a part by its arguments (m), per process: the parts depend on the parameters only,
    not on the sandbags or the stingers' housings, and their convex hulls were most of a build
    (a build makes every part three times; a campaign's worker or a Monte Carlo builds many
    configurations). Each call returns its own copy, so a caller may change it."""
    memo = functools.lru_cache(maxsize=512)(fn)

    @functools.wraps(fn)
    def part(*args):
        return memo(*args).copy()

    part.cache_clear = memo.cache_clear
    return part


@_reused
def tapered_plate(length: float, chord0: float, chord1: float, t0: float, t1: float, side: float) -> trimesh.Trimesh:
    """A wing-sheet segment from y=0 to y=side*length, chord centred on x=0.

    chord0/t0 at the inboard end, chord1/t1 at the outboard end (m); side +1 left, -1 right.
    """
    y1 = side * length
    v = []
    for y, c, t in ((0.0, chord0, t0), (y1, chord1, t1)):
        for x in (c / 2, -c / 2):
            for z in (t / 2, -t / 2):
                v.append((x, y, z))
    mesh = trimesh.convex.convex_hull(np.array(v))
    mesh.fix_normals()
    return mesh


@_reused
def edge_flange(length: float, chord0: float, chord1: float, t0: float, t1: float, depth: float, side: float, edge: float) -> trimesh.Trimesh:
    """The flange bent down along the leading (edge=+1) or trailing (edge=-1) edge of a segment."""
    y1 = side * length
    v = []
    for y, c, t in ((0.0, chord0, t0), (y1, chord1, t1)):
        x_out = edge * c / 2
        for x in (x_out, x_out - edge * t):
            for z in (-t / 2, -t / 2 - depth):
                v.append((x, y, z))
    mesh = trimesh.convex.convex_hull(np.array(v))
    mesh.fix_normals()
    return mesh


@_reused
def box_tube(length: float, width: float, height: float, wall: float, direction: float) -> trimesh.Trimesh:
    """A welded rectangular box section from x=0 to x=direction*length, one closed shell."""
    def ring(x: float, w: float, h: float) -> list[tuple[float, float, float]]:
        return [(x, -w / 2, -h / 2), (x, w / 2, -h / 2), (x, w / 2, h / 2), (x, -w / 2, h / 2)]

    x1 = direction * length
    v = ring(0, width, height) + ring(x1, width, height) + ring(0, width - 2 * wall, height - 2 * wall) + ring(x1, width - 2 * wall, height - 2 * wall)
    o0, o1, i0, i1 = 0, 4, 8, 12
    faces = []
    for k in range(4):
        a, b = k, (k + 1) % 4
        faces += [(o0 + a, o0 + b, o1 + b), (o0 + a, o1 + b, o1 + a)]  # outer wall
        faces += [(i0 + a, i1 + b, i0 + b), (i0 + a, i1 + a, i1 + b)]  # inner wall
        faces += [(o0 + a, i0 + b, o0 + b), (o0 + a, i0 + a, i0 + b)]  # end ring at x=0
        faces += [(o1 + a, o1 + b, i1 + b), (o1 + a, i1 + b, i1 + a)]  # end ring at x1
    mesh = trimesh.Trimesh(vertices=np.array(v), faces=np.array(faces), process=True)
    mesh.fix_normals()
    return mesh


@_reused
def centred_tube(length: float, width: float, height: float, wall: float) -> trimesh.Trimesh:
    """Box section centred on the origin along x (the wing box)."""
    mesh = box_tube(length, width, height, wall, 1.0)
    mesh.apply_translation((-length / 2, 0, 0))
    return mesh


@_reused
def plate(extents: tuple[float, float, float], centre: tuple[float, float, float]) -> trimesh.Trimesh:
    return trimesh.creation.box(extents=extents, transform=trimesh.transformations.translation_matrix(centre))


@_reused
def round_tube(length: float, diameter: float, wall: float, base: tuple[float, float, float]) -> trimesh.Trimesh:
    """A vertical steel tube standing on ``base`` (a leg)."""
    mesh = trimesh.creation.annulus(r_min=diameter / 2 - wall, r_max=diameter / 2, height=length, sections=24)
    mesh.apply_translation((base[0], base[1], base[2] + length / 2))
    return mesh


def stl_bytes(mesh: trimesh.Trimesh) -> bytes:
    buf = io.BytesIO()
    mesh.export(buf, file_type="stl")
    return buf.getvalue()
