"""Static cost: counts from the AST and cycles per architecture."""

from __future__ import annotations

from pathlib import Path

import pytest

from andar_py.device import profile_names
from andar_py.glsl import analyze_program, load_source, validate_shader
from andar_py.glsl.opcount import ARCHITECTURES, architecture_for
from andar_py.glsl.source import load_manifest


def test_profiles_map_to_their_shader_core():
    from andar_py.device import load_profile

    assert architecture_for(load_profile("droid")).name == "usse"
    assert architecture_for(load_profile("harmony")).name == "fp20"
    assert architecture_for(load_profile("xoom")).name == "fp20"
    assert architecture_for(load_profile("desktop")).name == "vec4"


def test_mediump_costs_half_of_highp_on_sgx_and_the_same_on_tegra(corpus: Path):
    med = validate_shader(corpus / "cost_mediump.frag", "droid").cycles_per_fragment
    high = validate_shader(corpus / "cost_highp.frag", "droid").cycles_per_fragment
    assert med is not None and high is not None
    assert med == pytest.approx(high / 2)
    med_t = validate_shader(corpus / "cost_mediump.frag", "xoom").cycles_per_fragment
    # Tegra 2 has no fragment highp: the guarded-free highp file fails there, so compare
    # mediump against the per-component weight directly
    assert ARCHITECTURES["fp20"].fragment_alu_per_component["mediump"] == 1.0
    assert med_t == pytest.approx(2 * med)


def test_constant_loop_costs_body_times_trips(corpus: Path):
    looped = validate_shader(corpus / "cost_loop.frag", "droid").cycles_per_fragment
    unrolled = validate_shader(corpus / "cost_mediump.frag", "droid").cycles_per_fragment
    assert looped is not None and unrolled is not None
    # 8 trips of the same multiply-add, plus the loop's own compare and increment
    assert looped >= unrolled
    assert looped < unrolled * 1.5
    assert validate_shader(corpus / "cost_loop.frag", "xoom").cycles_per_fragment == pytest.approx(
        2 * looped
    )


def test_dependent_texture_read_costs_more_on_sgx(corpus: Path):
    report = validate_shader(corpus / "cost_dependent.frag", "droid")
    arch = ARCHITECTURES["usse"]
    assert report.cycles_per_fragment is not None
    assert report.cycles_per_fragment >= 2 * arch.texture_issue + arch.texture_dependent_extra


def test_fresnel_variant_costs_more_than_plain_reflection_everywhere():
    entry = load_manifest()["programs"]["reflection"]
    for device in profile_names():
        costs = []
        for defines in ({}, {"FRESNEL": 1}):
            vs = load_source(entry["vertex"], defines)
            fs = load_source(entry["fragment"], defines)
            report = analyze_program(vs, fs, device)
            assert report.cycles_per_fragment > 0 and report.cycles_per_vertex > 0
            costs.append(report.cycles_per_fragment)
        assert costs[1] > costs[0], device


def test_reflection_reports_one_lookup_and_weights_differ_per_core():
    entry = load_manifest()["programs"]["reflection"]
    vs, fs = load_source(entry["vertex"]), load_source(entry["fragment"])
    cycles = {d: analyze_program(vs, fs, d).cycles_per_fragment for d in profile_names()}
    assert analyze_program(vs, fs, "droid").texture_lookups_per_fragment == 1
    # same silicon, same estimate; different cores, different estimates
    assert cycles["harmony"] == cycles["xoom"]
    assert len({cycles["droid"], cycles["xoom"], cycles["desktop"]}) == 3
