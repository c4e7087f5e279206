"""``andar validate``: check shaders against the GLSL ES 1.00 subset and device limits.

With no PATHS, every program × variant of ``glsl_es/programs.yaml`` is linked and checked
on each chosen profile; a variant whose ``requires`` lists an extension the profile lacks
is reported as not applicable (it does not fail). With PATHS, each ``.vert`` / ``.frag``
file (or every shader in a given folder) is checked alone, except that ``x.vert`` and
``x.frag`` given together are linked and checked as one program.

Exit status: 0 all pass, 1 any fails, 2 usage or I/O error.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .._io import is_dir, is_file
from ..errors import ConfigError, ShaderError

HELP = "validate shaders against GLSL ES 1.00 and device profiles (glslang + Appendix A)"

ALL_DEVICES = "all"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATHS",
        help="shader files or folders (default: every program x variant of glsl_es/programs.yaml)",
    )
    parser.add_argument(
        "--device",
        default=ALL_DEVICES,
        metavar="NAME|all",
        help="device profile name, or 'all' (default: all)",
    )
    parser.add_argument(
        "--define",
        action="append",
        default=[],
        metavar="K=V",
        help="extra #define injected after #version (repeatable)",
    )


def _parse_defines(items: list[str]) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not name:
            raise ConfigError(f"--define {item!r}: expected NAME=VALUE")
        out[name.strip()] = value.strip() if sep else "1"
    return out


def _devices(name: str) -> list[Any]:
    from ..profiles import load_profile, profile_names

    names = profile_names() if name == ALL_DEVICES else [name]
    return [load_profile(n) for n in names]


def _display(path: str) -> str:
    rel = os.path.relpath(path)
    return path if rel.startswith("..") else rel


def _shader_files(paths: list[str]) -> list[Path]:
    files: list[Path] = []
    for raw in paths:
        p = Path(raw)
        if is_dir(p):
            found = sorted([*p.glob("*.vert"), *p.glob("*.frag")])
            if not found:
                raise ShaderError(f"folder {raw!r} holds no .vert or .frag shaders")
            files.extend(found)
        elif is_file(p):
            files.append(p)
        else:
            raise ShaderError(f"shader {raw!r} does not exist")
    return files


def _jobs_for_paths(
    files: list[Path], profiles: list[Any], defines: dict[str, str]
) -> list[Callable[[], list[Any]]]:
    """One job per file and profile; a ``x.vert`` given with ``x.frag`` is linked as a program."""
    from ..glsl.source import load_source
    from ..glsl.validate import program_results, validate_shader

    by_stem: dict[Path, dict[str, Path]] = {}
    for f in files:
        by_stem.setdefault(f.with_suffix(""), {})[f.suffix] = f
    units: list[tuple[Path, ...]] = []
    for f in files:
        pair = by_stem[f.with_suffix("")]
        if ".vert" in pair and ".frag" in pair:
            unit = (pair[".vert"], pair[".frag"])
            if unit not in units:
                units.append(unit)
        else:
            units.append((f,))

    def job(unit: tuple[Path, ...], profile: Any) -> Callable[[], list[Any]]:
        if len(unit) == 1:
            return lambda: [validate_shader(unit[0], profile, defines)]

        def linked() -> list[Any]:
            vs = load_source(unit[0], defines, profile=profile.name)
            fs = load_source(unit[1], defines, profile=profile.name)
            return list(program_results(vs, fs, profile))

        return linked

    return [job(u, p) for p in profiles for u in units]


def _jobs_for_manifest(profiles: list[Any], extra: dict[str, str]) -> list[Callable[[], list[Any]]]:
    from ..glsl.source import load_manifest, load_source
    from ..glsl.validate import program_results

    manifest = load_manifest()
    jobs: list[Callable[[], list[Any]]] = []
    for profile in profiles:
        for program, entry in manifest["programs"].items():
            for variant in entry["variants"]:
                defines = {**variant["defines"], **extra}
                missing = [r for r in variant["requires"] if r not in profile.extensions]

                def job(
                    entry: dict[str, Any] = entry,
                    defines: dict[str, str] = defines,
                    missing: list[str] = missing,
                    profile: Any = profile,
                    program: str = program,
                ) -> list[Any]:
                    vs = load_source(entry["vertex"], defines, profile=profile.name)
                    fs = load_source(entry["fragment"], defines, profile=profile.name)
                    if missing:
                        return [_not_applicable(src, profile, program, missing) for src in (vs, fs)]
                    return list(program_results(vs, fs, profile, program=program))

                jobs.append(job)
    return jobs


def _not_applicable(src: Any, profile: Any, program: str, missing: list[str]) -> Any:
    from ..glsl.validate import Diagnostic, Severity, ValidationReport

    note = Diagnostic(
        str(src.path),
        0,
        Severity.INFO.value,
        "not_applicable",
        f"variant requires {', '.join(missing)}, which {profile.name!r} does not have",
    )
    return ValidationReport(
        file=str(src.path),
        stage=src.stage,
        device=profile.name,
        defines=src.defines_dict,
        ok=True,
        diagnostics=(note,),
        uniform_vectors=0,
        varying_vectors=0,
        attributes=0,
        samplers=0,
        cycles_per_fragment=None,
        applicable=False,
        program=program,
    )


def _human(result: Any) -> str:
    defines = " ".join(f"{k}={v}" for k, v in result.defines.items())
    status = "n/a " if not result.applicable else ("ok  " if result.ok else "FAIL")
    head = f"{status} {result.device:<12} {_display(result.file)}"
    if defines:
        head += f" [{defines}]"
    if result.program:
        head += f" (program {result.program})"
    if result.applicable:
        head += (
            f": uniforms {result.uniform_vectors}, varyings {result.varying_vectors}, "
            f"samplers {result.samplers}"
        )
        if result.stage == "vertex":
            head += f", attributes {result.attributes}"
            if result.cycles_per_vertex is not None:
                head += f", ~{result.cycles_per_vertex:g} cycles/vertex"
        elif result.cycles_per_fragment is not None:
            head += f", ~{result.cycles_per_fragment:g} cycles/fragment"
    lines = [head]
    for d in result.diagnostics:
        lines.append(f"    {_display(d.file)}:{d.line}: {d.severity} {d.rule}: {d.message}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from .._output import emit_json
    from ..glsl.validate import validate_many

    defines = _parse_defines(args.define)
    profiles = _devices(args.device)
    if args.paths:
        jobs = _jobs_for_paths(_shader_files(args.paths), profiles, defines)
    else:
        jobs = _jobs_for_manifest(profiles, defines)
    results = [r for group in validate_many(jobs) for r in group]
    if args.json:
        emit_json({"results": [r.to_json() for r in results]})
    else:
        for r in results:
            print(_human(r))
        failed = sum(1 for r in results if not r.ok)
        na = sum(1 for r in results if not r.applicable)
        print(
            f"{len(results)} results: {len(results) - failed - na} passed, {failed} failed, "
            f"{na} not applicable"
        )
    return 1 if any(not r.ok for r in results) else 0
