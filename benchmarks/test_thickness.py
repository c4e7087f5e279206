"""Refraction's d_N precomputation: the BVH ray caster on a 65k-triangle mesh, and its cache.

Method: d_N (Wyman's per-vertex thickness, :mod:`andar_py.scene.thickness`) of UV spheres of
radius 30 mm; the analytic answer is the diameter, 60 mm, at every vertex. Each benchmark checks
its output against it (within 1e-5 of the radius, float32 vertices) and times with the content
cache off unless the cache is what is timed.

- ``65k``: ``sphere(30, 256, 128)``, 65,024 triangles and 33,153 vertices (the Stanford bunny's
  size), through the BVH. The brute force it replaced took over two minutes and ~3 GB there.
- ``bvh_vs_brute_force``: a 3,968-triangle sphere through the BVH and through the O(V·T) brute
  force (:func:`~andar_py.scene.thickness.thickness_reference`), alternated call by call in one
  run; the ratio of their medians is in ``extra_info``. Both give identical values.
- ``500_objects``: a scene of 500 refractive objects sharing one primitive, read and its d_N
  fetched for every object; the mesh is built and ray cast once.
"""

from __future__ import annotations

import time

import numpy as np

from andar_py.scene import Scene, sphere
from andar_py.scene import thickness as th

RADIUS = 30.0  # mm
ROUNDS = 5  # alternated calls per side for the ratio


def _assert_diameter(mesh, dn) -> None:
    used = np.unique(mesh.faces)
    np.testing.assert_allclose(dn[used], 2 * RADIUS, rtol=0, atol=1e-5 * RADIUS)


def test_thickness_of_a_65k_triangle_sphere(benchmark) -> None:
    mesh = sphere(RADIUS, 256, 128)
    assert mesh.triangle_count == 65_024
    dn = benchmark.pedantic(
        th.thickness_along_normals, args=(mesh,), kwargs={"cache": False}, rounds=3, iterations=1
    )
    _assert_diameter(mesh, dn)
    benchmark.extra_info.update(triangles=mesh.triangle_count, vertices=mesh.vertex_count)


def test_thickness_bvh_vs_brute_force_on_a_4k_triangle_sphere(benchmark) -> None:
    mesh = sphere(RADIUS, 64, 32)
    fast, slow = [], []
    for _ in range(ROUNDS):
        t0 = time.perf_counter()
        ref = th.thickness_reference(mesh)
        t1 = time.perf_counter()
        dn = th.thickness_along_normals(mesh, cache=False)
        t2 = time.perf_counter()
        slow.append(t1 - t0)
        fast.append(t2 - t1)
    np.testing.assert_array_equal(dn, ref)
    _assert_diameter(mesh, dn)
    benchmark.pedantic(
        th.thickness_along_normals, args=(mesh,), kwargs={"cache": False}, rounds=3, iterations=1
    )
    ratio = float(np.median(slow) / np.median(fast))
    benchmark.extra_info.update(
        triangles=mesh.triangle_count,
        ms_bvh=1e3 * float(np.median(fast)),
        ms_brute_force=1e3 * float(np.median(slow)),
        brute_force_over_bvh=ratio,
    )
    assert ratio > 1.0


def test_a_500_object_scene_computes_its_shared_primitive_once(benchmark) -> None:
    ball = {"primitive": "sphere", "radius": RADIUS, "segments": 64, "rings": 32}
    doc = {
        "objects": [
            {
                "name": f"glass{i}",
                "mesh": ball,
                "material": {"type": "refraction"},
                "transform": {"translate": [i % 25 * 70, i // 25 * 70, RADIUS]},
            }
            for i in range(500)
        ]
    }

    def load_and_fetch() -> list[np.ndarray]:
        th.clear_thickness_cache()
        scene = Scene.from_dict(doc)
        return [o.mesh.thickness_n() for o in scene.objects]

    dns = benchmark.pedantic(load_and_fetch, rounds=3, iterations=1)
    assert len({id(dn) for dn in dns}) == 1
    _assert_diameter(sphere(RADIUS, 64, 32), dns[0])
