from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from andar_py.errors import ConfigError, FormatError
from andar_py.scene import cube, load_obj, plane, primitive, sphere, torus
from andar_py.scene import meshes as meshes_mod


def _face_normals(m):
    p = m.positions.astype(np.float64)
    f = m.faces
    return np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])


@pytest.mark.parametrize("mesh", [sphere(20, 24, 12), cube(30), torus(25, 8, 24, 12)])
def test_primitives_wind_counter_clockwise_seen_from_outside(mesh):
    fn = _face_normals(mesh)
    vn = mesh.normals[mesh.faces].mean(axis=1)
    assert np.all(np.einsum("ij,ij->i", fn, vn) > 0)
    assert np.allclose(np.linalg.norm(mesh.normals.astype(np.float64), axis=1), 1.0, atol=1e-5)


def test_sphere_has_no_degenerate_triangles_and_spans_its_radius():
    m = sphere(30, 16, 8)
    assert np.all(np.linalg.norm(_face_normals(m), axis=1) > 1e-6)
    lo, hi = m.bounds
    assert np.allclose(lo, -30, atol=1e-4) and np.allclose(hi, 30, atol=1e-4)
    assert m.triangle_count == 16 * 8 * 2 - 2 * 16


def test_plane_has_a_flat_aabb():
    lo, hi = plane(80, 40).bounds
    assert lo[2] == hi[2] == 0.0
    assert np.allclose(hi[:2] - lo[:2], (80, 40))


def test_primitive_by_name_and_unknown_name():
    assert primitive("cube", size=10).vertex_count == 24
    with pytest.raises(ConfigError, match="unknown primitive 'cone'"):
        primitive("cone")


def test_primitive_parameters_are_checked():
    with pytest.raises(
        ConfigError, match=r"radius must be a finite number in \[0, 1e\+07\] mm, got -1"
    ):
        sphere(-1)
    with pytest.raises(ConfigError, match="segments must be an integer"):
        sphere(10, segments=2)


def test_thickness_along_normals_of_a_sphere_is_its_diameter():
    dn = sphere(25, 24, 12).thickness_n()
    used = np.unique(sphere(25, 24, 12).faces)
    assert np.allclose(dn[used], 50.0, atol=0.5)


def test_thickness_of_an_open_plane_is_zero():
    assert np.all(plane().thickness_n() == 0.0)


OBJ = """# a unit square and a triangle, mixed corner forms
mtllib x.mtl
o thing
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
usemtl a
s off
f 1/1/1 2/2/1 3/3/1 4/4/1
f -5 -4 -1
"""


def test_obj_polygons_are_triangulated_and_missing_normals_computed(tmp_path: Path):
    p = tmp_path / "m.obj"
    p.write_text(OBJ)
    m = load_obj(p)
    assert m.triangle_count == 3
    assert np.all(np.isfinite(m.normals))
    assert np.allclose(np.linalg.norm(m.normals.astype(np.float64), axis=1), 1.0, atol=1e-5)
    assert m.texcoords is None  # the triangle's corners have none
    # The quad kept its explicit normal.
    quad_corners = m.faces[0]
    assert np.allclose(m.normals[quad_corners], (0, 0, 1))


def test_obj_with_texcoords_keeps_them(tmp_path: Path):
    p = tmp_path / "t.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    m = load_obj(p)
    assert m.texcoords is not None and m.texcoords.shape == (3, 2)
    assert np.allclose(m.normals, (0, 0, 1))


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("v 0 0\n", r"m\.obj:1: expected 3\.\.4 numbers"),
        ("v 0 0 0\nv 1 0 0\nf 1 2 3\n", r"m\.obj:3: vertex index '3' out of range \(have 2\)"),
        ("v 0 0 0\nf 1 1\n", r"m\.obj:2: a face needs 3 corners"),
        ("v 0 0 x\n", r"m\.obj:1: not a number"),
        ("v 0 0 nan\n", r"m\.obj:1: non-finite value"),
        ("bogus 1\n", r"m\.obj:1: unknown OBJ statement 'bogus'"),
        ("v 0 0 0\nf 1/a 1 1\n", r"m\.obj:2: malformed face corner '1/a'"),
        ("v 0 0 0\n", r"OBJ file has no faces"),
    ],
)
def test_obj_errors_name_file_and_line(tmp_path: Path, text: str, match: str):
    p = tmp_path / "m.obj"
    p.write_text(text)
    with pytest.raises(FormatError, match=match):
        load_obj(p)


def test_obj_missing_file():
    with pytest.raises(FormatError, match="cannot read OBJ file"):
        load_obj("/nonexistent/x.obj")


def test_obj_size_is_bounded(tmp_path: Path, monkeypatch):
    p = tmp_path / "big.obj"
    p.write_text("v 0 0 0\n" * 100)
    monkeypatch.setattr(meshes_mod, "MAX_OBJ_BYTES", 50)
    with pytest.raises(FormatError, match="exceeds 50"):
        load_obj(p)


def test_obj_degenerate_faces_give_zero_not_nan_normals(tmp_path: Path):
    p = tmp_path / "d.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")
    m = load_obj(p)
    assert np.all(np.isfinite(m.normals)) and np.all(m.normals == 0)


def test_an_obj_index_with_thousands_of_digits_is_out_of_range_not_a_value_error(tmp_path: Path):
    p = tmp_path / "huge.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 " + "9" * 5000 + "\n")
    with pytest.raises(FormatError, match=r"huge\.obj:4: vertex index '9999.*' out of range") as e:
        load_obj(p)
    assert len(str(e.value)) < 300


def test_obj_from_a_device_is_refused_at_the_size_limit(monkeypatch):
    # /dev/zero reports size 0 to stat(): the read itself must stop at the limit.
    monkeypatch.setattr(meshes_mod, "MAX_OBJ_BYTES", 1000)
    with pytest.raises(FormatError, match=r"OBJ file exceeds 1000 bytes .*MAX_OBJ_BYTES"):
        load_obj("/dev/zero")
