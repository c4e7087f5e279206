"""Device profiles: the bundled files load with sources, and bad files name file and key."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from andar_py.device import DeviceProfile, load_profile, profile_names
from andar_py.errors import ProfileError
from andar_py.profiles import LIMIT_KEYS, PROFILE_DIR, RendererKind

NAMES = ["desktop", "droid", "es2-minimum", "harmony", "xoom"]


def test_bundled_profile_names_are_the_five_devices():
    assert profile_names() == NAMES


@pytest.mark.parametrize("name", NAMES)
def test_every_bundled_profile_loads_with_all_limits_and_sources(name):
    p = load_profile(name)
    assert isinstance(p, DeviceProfile)
    assert p.name == name
    assert set(p.limits) == set(LIMIT_KEYS)
    assert all(isinstance(v, int) and v >= 0 for v in p.limits.values())
    assert all(e.startswith("GL_") for e in p.extensions)
    # every number and every extension carries a source
    assert all(isinstance(s, str) and s for s in p.sources.values())
    for key in LIMIT_KEYS:
        assert f"limits.{key}" in p.sources
    for e in p.extensions:
        assert f"extensions.{e}" in p.sources
    for key in ("gpu.clock_mhz", "cpu.mhz", "display.width", "driver.debug_factor"):
        assert key in p.sources
    assert p.gpu.clock_mhz > 0 and p.gpu.pipes >= 1 and p.display.refresh_hz > 0
    hash(p)  # usable as a cache key


def test_droid_is_a_tiler_with_highp_and_24_bit_depth():
    p = load_profile("droid")
    assert p.tiler and p.renderer is RendererKind.TILE_BASED
    assert p.fragment_highp
    assert p.depth_bits == 24 and p.depth_renderbuffer_bits == {16, 24}
    assert p.limits["MAX_TEXTURE_SIZE"] == 2048
    assert p.has_extension("GL_IMG_texture_npot") and p.npot.mipmap and not p.npot.repeat
    assert not p.depth_texture
    assert p.cpu.cores == 1 and p.cpu.neon
    assert p.display.size == (854, 480)


@pytest.mark.parametrize("name", ["harmony", "xoom"])
def test_tegra2_profiles_lack_depth_textures_highp_and_vertex_fetch(name):
    p = load_profile(name)
    assert not p.tiler
    assert not p.fragment_highp
    assert not p.has_extension("GL_OES_depth_texture") and not p.depth_texture
    assert not p.has_extension("OES_depth24")
    assert p.depth_bits == 16 and p.depth_renderbuffer_bits == {16}
    assert p.limits["MAX_VERTEX_TEXTURE_IMAGE_UNITS"] == 0
    assert p.limits["MAX_RENDERBUFFER_SIZE"] == 3839
    assert p.formats.float_stored_as_half
    assert not p.cpu.neon and p.cpu.cores == 2


def test_harmony_inherits_the_xoom_and_overrides_the_debug_driver():
    h, x = load_profile("harmony"), load_profile("xoom")
    assert h.limits == x.limits
    assert h.driver.debug_build and not x.driver.debug_build
    assert h.driver.debug_factor > 1.0 and x.driver.debug_factor == 1.0
    assert h.gpu.clock_mhz == 333 and x.gpu.clock_mhz == 300
    assert "GL_OES_EGL_image_external" in x.extensions - h.extensions


def test_calibrated_parameters_name_the_figure_they_fit():
    h = load_profile("harmony")
    assert "driver.debug_factor" in h.calibrated
    assert "12 FPS" in h.calibrated["driver.debug_factor"].fitted_to
    d = load_profile("droid")
    assert "3 FPS" in d.calibrated["tracking.cycles_per_pixel"].fitted_to
    assert d.sources["tracking.cycles_per_pixel"] == "calibrated"


def test_es2_minimum_has_the_spec_minimums():
    p = load_profile("es2-minimum")
    assert p.limits["MAX_TEXTURE_SIZE"] == 64
    assert p.limits["MAX_CUBE_MAP_TEXTURE_SIZE"] == 16
    assert p.limits["MAX_FRAGMENT_UNIFORM_VECTORS"] == 16
    assert p.extensions == frozenset()


def test_desktop_has_everything():
    p = load_profile("desktop")
    assert p.depth_texture and p.npot.repeat and p.fragment_highp
    assert "rgba32f" in p.formats.color_renderable


def test_has_extension_accepts_names_without_the_gl_prefix():
    p = load_profile("droid")
    assert p.has_extension("OES_depth24") and p.has_extension("GL_OES_depth24")
    assert p.limit("GL_MAX_TEXTURE_SIZE") == 2048
    with pytest.raises(ProfileError, match="no limit 'MAX_BOGUS'"):
        p.limit("MAX_BOGUS")


def test_profile_is_frozen():
    p = load_profile("droid")
    with pytest.raises(AttributeError):
        p.name = "other"  # type: ignore[misc]


def test_load_profile_returns_a_profile_unchanged_and_loads_paths():
    p = load_profile("xoom")
    assert load_profile(p) is p
    assert load_profile(PROFILE_DIR / "xoom.yaml") == p


def test_any_path_like_names_a_profile_file_and_other_types_are_refused():
    class ProfilePath:  # an os.PathLike that is not a pathlib.Path
        def __fspath__(self) -> str:
            return str(PROFILE_DIR / "xoom.yaml")

    assert load_profile(ProfilePath()) == load_profile("xoom")  # type: ignore[arg-type]
    with pytest.raises(
        ProfileError, match=r"must be a name, a path or a DeviceProfile, got \[0, "
    ) as exc:
        load_profile(list(range(10_000)))  # type: ignore[arg-type]
    assert len(str(exc.value)) < 200  # the value is quoted briefly, not in full
    with pytest.raises(ProfileError, match=r"got 5$"):
        load_profile(5)  # type: ignore[arg-type]


def test_unknown_profile_name_lists_the_known_ones():
    with pytest.raises(ProfileError, match=r"unknown device profile 'nexus'.*droid"):
        load_profile("nexus")


# --- bad files ----------------------------------------------------------------------------


def _droid() -> dict:
    return yaml.safe_load((PROFILE_DIR / "droid.yaml").read_text())


def _write(tmp_path: Path, data: dict, name: str = "bad.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_missing_key_names_file_and_key(tmp_path):
    d = _droid()
    del d["gpu"]["clock_mhz"]
    path = _write(tmp_path, d)
    with pytest.raises(ProfileError, match=r"bad\.yaml: key 'gpu\.clock_mhz': missing"):
        load_profile(path)


def test_missing_section_names_the_key(tmp_path):
    d = _droid()
    del d["display"]
    with pytest.raises(ProfileError, match=r"key 'display\.width': missing"):
        load_profile(_write(tmp_path, d))


def test_negative_rate_names_the_key_and_value(tmp_path):
    d = _droid()
    d["gpu"]["texel_rate_mtex_s"]["value"] = -110
    with pytest.raises(ProfileError, match=r"key 'gpu\.texel_rate_mtex_s': must be > 0, got -110"):
        load_profile(_write(tmp_path, d))


def test_zero_pipes_is_rejected(tmp_path):
    d = _droid()
    d["gpu"]["pipes"]["value"] = 0
    with pytest.raises(ProfileError, match=r"key 'gpu\.pipes': must be >= 1, got 0"):
        load_profile(_write(tmp_path, d))


def test_wrong_type_names_the_key(tmp_path):
    d = _droid()
    d["limits"]["MAX_TEXTURE_SIZE"]["value"] = "2048"
    with pytest.raises(
        ProfileError, match=r"'limits\.MAX_TEXTURE_SIZE': expected an integer, got '2048'"
    ):
        load_profile(_write(tmp_path, d))


def test_an_error_carries_the_file_and_key_and_quotes_a_big_value_briefly(tmp_path):
    d = _droid()
    d["gpu"]["clock_mhz"]["value"] = list(range(10_000))
    path = _write(tmp_path, d)
    with pytest.raises(
        ProfileError, match=r"'gpu\.clock_mhz': expected a number, got \[0, 1,"
    ) as exc:
        load_profile(path)
    assert exc.value.key == "gpu.clock_mhz" and exc.value.path == str(path.resolve())
    assert len(str(exc.value)) < len(str(path.resolve())) + 200


def test_boolean_where_a_number_is_expected_is_rejected(tmp_path):
    d = _droid()
    d["cpu"]["mhz"]["value"] = True
    with pytest.raises(ProfileError, match=r"'cpu\.mhz': expected a number, got True"):
        load_profile(_write(tmp_path, d))


def test_number_without_source_is_rejected(tmp_path):
    d = _droid()
    d["gpu"]["clock_mhz"] = {"value": 110}
    with pytest.raises(
        ProfileError, match=r"'gpu\.clock_mhz\.source': every number needs a source"
    ):
        load_profile(_write(tmp_path, d))


def test_bare_number_is_rejected(tmp_path):
    d = _droid()
    d["gpu"]["clock_mhz"] = 110
    with pytest.raises(ProfileError, match=r"'gpu\.clock_mhz': expected \{value: \.\.\., source"):
        load_profile(_write(tmp_path, d))


def test_calibrated_number_must_name_its_figure(tmp_path):
    d = _droid()
    del d["tracking"]["cycles_per_pixel"]["fitted_to"]
    with pytest.raises(ProfileError, match=r"'tracking\.cycles_per_pixel\.fitted_to'"):
        load_profile(_write(tmp_path, d))


def test_unknown_limit_key_is_rejected(tmp_path):
    d = _droid()
    d["limits"]["MAX_TEXTUR_SIZE"] = {"value": 1, "source": "typo"}
    with pytest.raises(
        ProfileError, match=r"key 'limits': unknown limit keys \['MAX_TEXTUR_SIZE'\]"
    ):
        load_profile(_write(tmp_path, d))
    d["limits"][7] = {"value": 1, "source": "typo"}  # keys of two types still sort
    with pytest.raises(ProfileError, match=r"unknown limit keys \[7, 'MAX_TEXTUR_SIZE'\]"):
        load_profile(_write(tmp_path, d))


def test_unknown_format_name_is_rejected(tmp_path):
    d = _droid()
    d["formats"]["color_renderable"]["value"].append("rgb10")
    with pytest.raises(
        ProfileError, match=r"'formats\.color_renderable': unknown format names \['rgb10'\]"
    ):
        load_profile(_write(tmp_path, d))


def test_depth_sampleable_needs_the_extension(tmp_path):
    d = _droid()
    d["formats"]["depth_sampleable"]["value"] = ["depth16"]
    with pytest.raises(ProfileError, match="needs GL_OES_depth_texture"):
        load_profile(_write(tmp_path, d))


def test_bad_renderer_and_extension_entries_are_rejected(tmp_path):
    d = _droid()
    d["renderer"]["value"] = "deferred"
    with pytest.raises(ProfileError, match=r"key 'renderer': expected one of"):
        load_profile(_write(tmp_path, d))
    d = _droid()
    d["extensions"].append({"name": "OES_foo", "source": "x"})
    with pytest.raises(
        ProfileError, match=r"extensions\[\d+\]\.name': extension names start with 'GL_'"
    ):
        load_profile(_write(tmp_path, d, "bad2.yaml"))


def test_not_yaml_and_not_a_mapping_are_rejected(tmp_path):
    p = tmp_path / "broken.yaml"
    p.write_text("name: [unclosed\n")
    with pytest.raises(ProfileError, match=r"broken\.yaml:2: invalid YAML"):
        load_profile(p)
    p.write_text("- just\n- a list\n")
    with pytest.raises(ProfileError, match="must be a mapping"):
        load_profile(p)


def test_base_inheritance_overrides_single_keys(tmp_path):
    d = {
        "base": "xoom",
        "name": "xoom-fast",
        "gpu": {"clock_mhz": {"value": 400, "source": "[S28] AP25"}},
    }
    p = load_profile(_write(tmp_path, d, "fast.yaml"))
    assert p.name == "xoom-fast" and p.gpu.clock_mhz == 400
    assert p.gpu.pipes == load_profile("xoom").gpu.pipes
    assert p.sources["gpu.clock_mhz"] == "[S28] AP25"


def test_base_cycle_and_unknown_base_are_rejected(tmp_path):
    a = {"base": "b.yaml", "name": "a"}
    b = {"base": "a.yaml", "name": "b"}
    _write(tmp_path, b, "b.yaml")
    with pytest.raises(ProfileError, match="inherit in a cycle"):
        load_profile(_write(tmp_path, a, "a.yaml"))
    with pytest.raises(ProfileError, match="key 'base': unknown profile 'nope'"):
        load_profile(_write(tmp_path, {"base": "nope", "name": "c"}, "c.yaml"))


def test_to_dict_is_json_ready():
    import json

    d = load_profile("harmony").to_dict()
    text = json.dumps(d)
    assert '"name": "harmony"' in text
    assert d["calibrated"]["driver.debug_factor"]["fitted_to"]
    assert copy.deepcopy(d) == d
