"""Wyman's d_N through the BVH: equal to the brute force, right on the analytic sphere, bounded.

Tolerances
----------
- BVH against brute force (:func:`thickness_reference`, the O(V·T) definition andar_py 0.1
  used): exactly equal. Both run the same Möller–Trumbore expressions in float64 on the same
  (ray, triangle) pairs, and the tree's padded boxes never cull a pair the brute force would
  hit, so the nearest hit, and the float32 it rounds to, is the same; an inequality would be a
  culled triangle.
- Against the analytic sphere (2r through the centre): the UV sphere's antipode of a vertex is a
  vertex, so the hit is the far vertex itself; 1e-5·r covers float32 vertex positions.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py import limits
from andar_py.errors import ConfigError
from andar_py.scene import Mesh, cube, load_obj, plane, sphere, thickness_along_normals, torus
from andar_py.scene import thickness as th
from andar_py.scene.meshes import _make, _vertex_normals


def _fresh(mesh: Mesh) -> Mesh:
    """The same geometry as a new Mesh with an empty per-mesh cache."""
    return dataclasses.replace(mesh, _cache={})


def _soup(seed: int, n_tri: int, closed: bool) -> Mesh:
    """A random mesh: a noisy sphere (closed) or a random triangle soup, smooth normals."""
    rng = np.random.default_rng(seed)
    if closed:
        base = sphere(20.0, 12, 6)
        p = base.positions.astype(np.float64) * rng.uniform(0.7, 1.3, (base.vertex_count, 1))
        faces = base.faces
    else:
        p = rng.uniform(-30, 30, (3 * n_tri, 3))
        faces = np.arange(3 * n_tri).reshape(-1, 3)
    return _make(p, _vertex_normals(p, faces), faces, name=f"soup{seed}")


MESHES = {
    "sphere": sphere(25, 24, 12),
    "torus": torus(30, 10, 32, 16),
    "cube": cube(40),
    "plane": plane(),
    "thin_sphere": sphere(25, 64, 3),  # long slivers: boxes far larger than their triangles
    "zero_normals": dataclasses.replace(
        sphere(10, 8, 4), normals=np.zeros((45, 3), np.float32), _cache={}
    ),
}


@pytest.mark.parametrize("name", sorted(MESHES))
def test_bvh_thickness_equals_the_brute_force(name):
    mesh = MESHES[name]
    fast = thickness_along_normals(mesh, cache=False)
    ref = th.thickness_reference(mesh)
    assert fast.dtype == np.float32 and fast.shape == (mesh.vertex_count,)
    np.testing.assert_array_equal(fast, ref)


@given(st.integers(0, 2**32 - 1), st.integers(1, 300), st.booleans())
def test_bvh_thickness_equals_the_brute_force_on_random_meshes(seed, n_tri, closed):
    mesh = _soup(seed, n_tri, closed)
    np.testing.assert_array_equal(
        thickness_along_normals(mesh, cache=False), th.thickness_reference(mesh)
    )


def test_an_obj_mesh_with_shared_edges_and_a_pole_matches_the_brute_force(tmp_path):
    # Rays through shared edges and vertices are the cases the barycentric slack exists for.
    lines = ["v 0 0 10", "v 0 0 -10"] + [
        f"v {10 * np.cos(a):.6f} {10 * np.sin(a):.6f} 0" for a in np.linspace(0, 2 * np.pi, 9)[:-1]
    ]
    lines += [f"f 1 {3 + k} {3 + (k + 1) % 8}" for k in range(8)]
    lines += [f"f 2 {3 + (k + 1) % 8} {3 + k}" for k in range(8)]
    (tmp_path / "bipyramid.obj").write_text("\n".join(lines) + "\n")
    mesh = load_obj(tmp_path / "bipyramid.obj")
    dn = thickness_along_normals(mesh, cache=False)
    np.testing.assert_array_equal(dn, th.thickness_reference(mesh))
    assert dn[0] == pytest.approx(20.0, rel=1e-6)  # pole to pole along -z


@pytest.mark.parametrize(("segments", "rings"), [(24, 12), (64, 32), (128, 64)])
def test_thickness_of_a_sphere_is_its_diameter(segments, rings):
    r = 30.0
    mesh = sphere(r, segments, rings)
    dn = thickness_along_normals(mesh, cache=False)
    used = np.unique(mesh.faces)
    np.testing.assert_allclose(dn[used], 2 * r, rtol=0, atol=1e-5 * r)


def test_results_do_not_depend_on_the_pair_budget_that_bounds_memory(monkeypatch):
    # With the budget cut to a few hundred pairs, every level and leaf batch is sliced (and the
    # brute force chunked to a few rays): the same answer comes out of the small pieces.
    mesh = torus(30, 10, 32, 16)
    expected = thickness_along_normals(mesh, cache=False)
    monkeypatch.setattr(th, "MAX_PAIRS", 256)
    np.testing.assert_array_equal(thickness_along_normals(mesh, cache=False), expected)
    np.testing.assert_array_equal(th.thickness_reference(mesh, max_pairs=5000), expected)


def test_rays_that_meet_nothing_get_zero():
    bvh = th.TriangleBvh.build(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float), [[0, 1, 2]])
    o = np.array([[0.2, 0.2, 1.0], [0.2, 0.2, 1.0], [5.0, 5.0, 1.0], [0.2, 0.2, 1.0]])
    d = np.array([[0, 0, -1.0], [0, 0, 1.0], [0, 0, -1.0], [0, 0, 0.0]])
    t = bvh.nearest_hits(o, d, 1e-9)
    assert t[0] == pytest.approx(1.0) and np.all(np.isinf(t[1:]))


def test_the_tree_is_complete_and_its_boxes_hold_their_triangles():
    mesh = torus(30, 10, 24, 12)
    bvh = th.TriangleBvh.build(mesh.positions, mesh.faces)
    n = mesh.triangle_count
    assert bvh.leaves >= n / th.LEAF_TRIANGLES and bvh.leaves & (bvh.leaves - 1) == 0
    assert bvh.lo.shape == (3, 2 * bvh.leaves - 1)
    assert sorted(bvh.order.tolist()) == list(range(n))
    corners = np.stack([bvh.a, bvh.a + bvh.e1, bvh.a + bvh.e2])  # (3 corners, 3 axes, T)
    leaf_of = bvh.leaves - 1 + np.arange(n) // th.LEAF_TRIANGLES
    node = leaf_of
    for _level in range(bvh.depth + 1):  # every ancestor's box holds the triangle too
        assert np.all(corners >= bvh.lo[:, node][None]) and np.all(corners <= bvh.hi[:, node][None])
        node = (node - 1) // 2
    empty = np.isnan(bvh.lo[0])
    assert empty.sum() == bvh.leaves - -(-n // th.LEAF_TRIANGLES) + empty[: bvh.leaves - 1].sum()


def test_identical_meshes_share_one_cached_result(monkeypatch):
    th.clear_thickness_cache()
    builds = []
    original = th.TriangleBvh.build

    def counting(positions, faces):
        builds.append(len(faces))
        return original(positions, faces)

    monkeypatch.setattr(th.TriangleBvh, "build", staticmethod(counting))
    first = sphere(20, 32, 16).thickness_n()
    second = sphere(20, 32, 16).thickness_n()  # a different Mesh object, same content
    assert second is first and len(builds) == 1
    other = sphere(21, 32, 16).thickness_n()
    assert len(builds) == 2 and other[0] == pytest.approx(42.0, rel=1e-5)
    with pytest.raises(ValueError, match="read-only"):
        first[0] = 0.0


def test_the_content_cache_is_bounded(monkeypatch):
    th.clear_thickness_cache()
    monkeypatch.setattr(th, "CACHE_BYTES", 3 * sphere(10, 8, 4).vertex_count * 4)
    for radius in range(1, 6):
        thickness_along_normals(sphere(float(radius), 8, 4))
    assert len(th._CACHE) == 3  # the three most recent
    th.clear_thickness_cache()
    assert len(th._CACHE) == 0


def test_a_refractive_mesh_past_the_limit_is_refused_before_any_ray_is_cast(monkeypatch):
    monkeypatch.setattr(limits, "MAX_REFRACTION_TRIANGLES", 100)
    monkeypatch.setattr(th.TriangleBvh, "build", None)  # would fail if reached
    mesh = _fresh(sphere(10, 16, 8))
    with pytest.raises(ConfigError, match=r"224 triangles.*at most 100 .*MAX_REFRACTION_TRIANGLES"):
        mesh.thickness_n()
