"""Appendix A §7 packing: the cases a naive count gets wrong, and its invariants."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.glsl.ast import GlslType
from andar_py.glsl.packing import PackItem, expand, pack, type_columns, type_rows

FLOAT = GlslType("float")
VEC2 = GlslType("float", rows=2)
VEC3 = GlslType("float", rows=3)
VEC4 = GlslType("float", rows=4)
MAT2 = GlslType("float", rows=2, cols=2)
MAT3 = GlslType("float", rows=3, cols=3)
MAT4 = GlslType("float", rows=4, cols=4)


def _arr(t: GlslType, n: int) -> GlslType:
    return GlslType(t.base, rows=t.rows, cols=t.cols, array=n)


def _many(t: GlslType, n: int, prefix: str = "v"):
    return [(f"{prefix}{i}", t) for i in range(n)]


def test_eight_vec3_and_eight_float_fit_eight_rows():
    result = pack(_many(VEC3, 8, "a") + _many(FLOAT, 8, "b"), 8)
    assert result.fits
    assert result.rows_used == 8
    assert result.naive_vectors == 16  # what a naive vector count would reject


def test_sixteen_vec2_pair_up_into_eight_rows():
    assert pack(_many(VEC2, 16), 8).fits
    result = pack(_many(VEC2, 17), 8)
    assert not result.fits and result.failed == "v16" and result.rows_used == 9


def test_vec2_never_shares_a_row_with_vec3():
    # 24 components would fit 6 rows; the packing needs 9
    result = pack([("a", _arr(VEC3, 6)), ("b", _arr(VEC2, 3))], 8)
    assert not result.fits
    assert result.rows_used == 9


def test_mat2_takes_two_full_rows_per_element():
    assert pack([("m", _arr(MAT2, 4))], 8).fits
    result = pack([("m", _arr(MAT2, 4)), ("f", FLOAT)], 8)
    assert not result.fits and result.failed == "f"
    assert pack([("m", _arr(MAT2, 5))], 8).rows_used == 10


def test_arrays_of_vec3_leave_column_three_to_scalars():
    result = pack([("a", _arr(VEC3, 8)), ("b", _arr(FLOAT, 8))], 8)
    assert result.fits and result.rows_used == 8
    assert not pack([("a", _arr(VEC3, 8)), ("b", _arr(FLOAT, 9))], 8).fits


def test_mat3_and_scalars_share_rows():
    assert pack([("m", MAT3), ("x", FLOAT), ("y", FLOAT), ("z", FLOAT)], 3).fits


def test_array_larger_than_the_grid_is_rejected_early():
    result = pack([("big", _arr(MAT4, 3))], 8)
    assert not result.fits and result.failed == "big" and result.rows_used == 12


def test_structs_expand_into_fields():
    light = GlslType("struct", array=2, fields=(("dir", VEC3), ("k", FLOAT)))
    items = expand("u_light", light)
    assert [it.name for it in items] == [
        "u_light[0].dir",
        "u_light[0].k",
        "u_light[1].dir",
        "u_light[1].k",
    ]
    assert pack([("u_light", light)], 2).fits


def test_empty_set_uses_no_rows():
    assert pack([], 8) == pack([], 8)
    assert pack([], 8).rows_used == 0 and pack([], 8).fits


_TYPES = st.sampled_from([FLOAT, VEC2, VEC3, VEC4, MAT2, MAT3, MAT4])


@given(st.lists(st.tuples(_TYPES, st.integers(1, 4)), max_size=12), st.integers(1, 32))
def test_rows_used_lies_between_the_component_bound_and_the_vector_sum(spec, max_rows):
    items = [PackItem(f"v{i}", t, n) for i, (t, n) in enumerate(spec)]
    result = pack(items, max_rows)
    lower = math.ceil(sum(it.type.components * it.count for it in items) / 4)
    if result.fits:
        assert lower <= result.rows_used <= min(result.naive_vectors, max_rows)
        assert pack(items, max_rows + 1).fits  # more rows never hurt
    else:
        assert result.rows_used > max_rows
        assert pack(items, result.rows_used).fits


# The cases of ANGLE's VariablePacker_test.cpp that exist in GLSL ES 1.00.
_ES100_TYPES = [
    MAT4,
    MAT2,
    VEC4,
    GlslType("int", rows=4),
    GlslType("bool", rows=4),
    MAT3,
    VEC3,
    GlslType("int", rows=3),
    GlslType("bool", rows=3),
    VEC2,
    GlslType("int", rows=2),
    GlslType("bool", rows=2),
    FLOAT,
    GlslType("int"),
    GlslType("bool"),
    GlslType("sampler2D"),
    GlslType("samplerCube"),
]


@pytest.mark.parametrize("t", _ES100_TYPES, ids=lambda t: t.glsl_name)
def test_angle_single_type_limits_in_sixteen_rows(t: GlslType):
    rows = type_rows(t)
    cols = type_columns(t)
    assert pack([("one", t)], 16).fits
    n = 16 // rows
    assert pack([("arr", _arr(t, n) if n > 1 else t)], 16).fits
    assert not pack([("arr", _arr(t, n + 1))], 16).fits
    singles = n * (1 if cols > 2 else 4 // cols)
    assert pack(_many(t, singles), 16).fits
    assert not pack(_many(t, singles + 1), 16).fits


def test_angle_spec_example_fits_sixteen_rows():
    spec = [
        ("a", VEC4),
        ("b", MAT3),
        ("c", MAT3),
        ("d", _arr(VEC2, 6)),
        ("e", _arr(VEC2, 4)),
        ("f", VEC2),
        ("g", _arr(FLOAT, 3)),
        ("h", _arr(FLOAT, 2)),
        ("i", FLOAT),
    ]
    assert pack(spec, 16).fits
    inner = GlslType("struct", fields=(("m", MAT3), ("d", _arr(VEC2, 6)), ("e", _arr(VEC2, 4))))
    outer = GlslType(
        "struct",
        fields=(
            ("a", VEC4),
            ("b", MAT3),
            ("inner", inner),
            ("f", VEC2),
            ("g", _arr(FLOAT, 3)),
            ("h", _arr(FLOAT, 2)),
            ("i", FLOAT),
        ),
    )
    assert pack([("s", outer)], 16).fits


def test_angle_scalars_reuse_rows():
    bools = [(f"u{i}", _arr(GlslType("bool"), 129)) for i in range(4)]
    assert pack(bools, 512).fits
    mixed = [("a", _arr(VEC2, 257)), ("b", _arr(FLOAT, 257)), ("c", _arr(GlslType("int"), 257))]
    assert pack(mixed, 512).fits


def test_rows_used_does_not_depend_on_the_limit():
    # a tall grid lets the best-fit scalar rule open fresh rows; rows_used is the fewest
    spec = [("mvp", MAT4), ("nm", _arr(MAT3, 2)), ("dir", VEC3), ("pair", VEC2)]
    spec += _many(FLOAT, 3, "s")
    small, tall = pack(spec, 12), pack(spec, 1024)
    assert small.fits and tall.fits
    assert small.rows_used == tall.rows_used == 12
    assert not pack(spec, 11).fits
