"""The per-device asset bundle an Android app ships: ``andar bundle --device NAME --out DIR``.

Layout of ``DIR`` (every path relative to it, ``/``-separated)::

    manifest.json         every other file with its sha256 and size (see below)
    device.json           the device profile (DeviceProfile.to_dict, without the local path)
    shaders/<program>/<variant>.vert|.frag
                          each program × variant of glsl_es/programs.yaml that applies to the
                          device, as its GLES 2.0 compiler gets it: #includes inlined, the
                          variant's #defines injected after #version, #line directives kept
                          (source string n = ``sources[n]`` in shaders.json, so a driver's
                          "ERROR: 2:14" names a line of the original file)
    shaders.json          the programs: variant → defines, files, sources; skipped variants
                          (a required extension the device lacks) with the reason
    validation.json       the andar_py.glsl report of every variant on this device
    camera/camera_para.dat    ARToolKit v4 (what artoolkitX / ARToolKit5 read)
    camera/camera_para_v1.dat ARToolKit v1, only for a v1 model (what AndAR's ARToolKit 2.72 reads)
    camera/camera.json    exact (keeps the native ARToolKit factors)
    markers.json          [{name, pattern, size_mm, resolution}]
    patterns/<name>.patt  ARToolKit pattern files
    scene.yaml, meshes/*  the scene, if given, rewritten to reference the bundle's own files

``manifest.json``: ``{"format": "andar-bundle", "format_version": 1, "device": NAME,
"andar_py": VERSION, "files": [{"path", "sha256", "size"}, ...]}`` sorted by path; nothing in
the bundle carries a time stamp, so the same inputs give byte-identical bundles.

The bundle is built in a temporary folder beside ``DIR`` and renamed over it
(:func:`andar_py._io.atomic_dir`): if any shader fails validation on the device, or anything
else goes wrong, :class:`~andar_py.errors.ShaderError` (or another AndarError) is raised,
nothing is left half-written and a previous bundle at ``DIR`` is untouched. ``DIR`` is checked
before any work: it is replaced only if it is new, empty or an unchanged previous bundle —
one whose ``.andar-output.json`` (the signed list of the files andar wrote, which Android's
asset packager leaves out as a hidden file) still matches it; any other folder is refused.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import stat
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from andar_py import __version__, limits
from andar_py._io import (
    OUTPUT_MARKER,
    as_path,
    atomic_dir,
    brief,
    check_output_dir,
    load_json,
    load_yaml,
    read_limited,
    write_bytes_atomic,
)
from andar_py.camera import CameraParams
from andar_py.errors import ConfigError, FormatError, SceneError, ShaderError
from andar_py.glsl.source import MANIFEST_PATH, ShaderSource, load_manifest, load_source
from andar_py.glsl.validate import ProgramReport, analyze_program
from andar_py.tracking import Pattern, marker_size_mm, parse_marker

from .live import DEFAULT_MARKER_SIZE_MM, marker_value

if TYPE_CHECKING:  # pragma: no cover
    from andar_py.scene import Scene

__all__ = [
    "BUNDLE_FORMAT",
    "BUNDLE_FORMAT_VERSION",
    "BundleFile",
    "BundleReport",
    "MarkerEntry",
    "build_bundle",
    "parse_marker_arg",
    "verify_bundle",
]

BUNDLE_FORMAT = "andar-bundle"
BUNDLE_FORMAT_VERSION = 1
MANIFEST_NAME = "manifest.json"
OUTPUT_KIND = "bundle"  # recorded in the bundle folder's signed marker
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*\Z")


@dataclass(frozen=True)
class BundleFile:
    """One file of a bundle: path relative to the bundle, sha256 (hex), size in bytes."""

    path: str
    sha256: str
    size: int

    def to_json(self) -> dict[str, Any]:
        return {"path": self.path, "sha256": self.sha256, "size": self.size}


@dataclass(frozen=True)
class MarkerEntry:
    """A marker to ship: name, pattern file, printed size (mm).

    ``size_mm`` is checked as every marker size is (:func:`andar_py.tracking.marker_size_mm`:
    a number in ``MIN_MARKER_SIZE_MM`` .. ``MAX_MARKER_SIZE_MM``), so that a bundle never
    ships a size the tracker would refuse.
    """

    name: str
    pattern: Path
    size_mm: float = DEFAULT_MARKER_SIZE_MM

    def __post_init__(self) -> None:
        size = marker_size_mm(self.size_mm, f"marker {brief(self.name)}", "size_mm")
        object.__setattr__(self, "size_mm", size)


@dataclass(frozen=True)
class BundleReport:
    """What :func:`build_bundle` wrote."""

    path: Path
    device: str
    files: tuple[BundleFile, ...]
    programs: int
    variants: int
    skipped: int
    markers: tuple[str, ...]

    def to_json(self) -> dict[str, Any]:
        return {
            "path": str(self.path),
            "device": self.device,
            "programs": self.programs,
            "variants": self.variants,
            "skipped": self.skipped,
            "markers": list(self.markers),
            "files": [f.to_json() for f in self.files],
        }


def parse_marker_arg(text: str) -> MarkerEntry:
    """``NAME=PATT[:SIZE_MM]`` → MarkerEntry, by :func:`andar_py.tracking.parse_marker` (the
    one syntax of every ``--marker``; the size within the documented range)."""
    m = parse_marker(str(text))
    return MarkerEntry(m.name, m.pattern, m.size_mm)


def _check_name(name: str, where: str) -> None:
    if not _NAME.match(name):
        raise ConfigError(
            f"{where}: marker name {name!r} must be letters, digits, '_', '-', '.' (a file name)"
        )


def _slug(defines: Mapping[str, str]) -> str:
    if not defines:
        return "default"
    parts = [k.lower() if v == "1" else f"{k.lower()}_{v}" for k, v in sorted(defines.items())]
    return re.sub(r"[^a-z0-9_.-]+", "_", "-".join(parts))


def _json_bytes(obj: Any) -> bytes:
    """The bundle's JSON encoding: sorted keys, 2-space indent, a final newline (reproducible)."""
    return (json.dumps(obj, indent=2, sort_keys=True) + "\n").encode("utf-8")


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


class _Writer:
    """Writes into the temporary bundle folder and remembers every file's hash."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self.files: dict[str, BundleFile] = {}

    def bytes(self, rel: str, data: bytes) -> str:
        if rel in self.files:
            raise ConfigError(f"bundle path {rel!r} would be written twice")
        write_bytes_atomic(self.root / rel, data)
        self.files[rel] = BundleFile(rel, _sha256(data), len(data))
        return rel

    def json(self, rel: str, obj: Any) -> str:
        return self.bytes(rel, _json_bytes(obj))


def _relative_source(path: Path, shader_root: Path) -> str:
    try:
        return path.resolve().relative_to(shader_root.resolve()).as_posix()
    except ValueError:
        return path.name


def _diag_json(d: Any, shader_root: Path) -> dict[str, Any]:
    return {
        "file": _relative_source(Path(d.file), shader_root) if d.file else "",
        "line": d.line,
        "severity": d.severity,
        "rule": d.rule,
        "message": d.message,
    }


def _report_json(report: ProgramReport, shader_root: Path) -> dict[str, Any]:
    return {
        "ok": report.ok,
        "diagnostics": [_diag_json(d, shader_root) for d in report.diagnostics],
        "uniform_vectors": dict(report.uniform_vectors),
        "varying_vectors": report.varying_vectors,
        "attributes": report.attributes,
        "samplers": dict(report.samplers),
        "cycles_per_fragment": report.cycles_per_fragment,
        "cycles_per_vertex": report.cycles_per_vertex,
        "texture_lookups_per_fragment": report.texture_lookups_per_fragment,
    }


def _shader_files(w: _Writer, profile: Any, manifest_path: Path | None) -> tuple[int, int, int]:
    """Resolve, validate and write every applicable program × variant; refuse on any failure."""
    manifest = load_manifest(manifest_path)
    shader_root = (manifest_path or MANIFEST_PATH).resolve().parent
    programs_json: dict[str, Any] = {}
    validation: list[dict[str, Any]] = []
    staged: list[tuple[str, str]] = []
    failures: list[str] = []
    n_variants = n_skipped = 0
    for prog_name, prog in sorted(manifest["programs"].items()):
        entry: dict[str, Any] = {
            "vertex_file": prog["vertex"],
            "fragment_file": prog["fragment"],
            "variants": {},
            "skipped": [],
        }
        seen: set[str] = set()
        for variant in prog["variants"]:
            defines: dict[str, str] = dict(variant["defines"])
            requires = list(variant["requires"])
            slug = _slug(defines)
            if slug in seen:
                raise ConfigError(f"programs.{prog_name}: two variants map to the name {slug!r}")
            seen.add(slug)
            missing = [r for r in requires if not profile.has_extension(r)]
            if missing:
                n_skipped += 1
                entry["skipped"].append(
                    {"variant": slug, "defines": defines, "requires": requires, "missing": missing}
                )
                validation.append(
                    {
                        "program": prog_name,
                        "variant": slug,
                        "defines": defines,
                        "applicable": False,
                        "missing_extensions": missing,
                    }
                )
                continue
            n_variants += 1
            vs: ShaderSource = load_source(
                shader_root / prog["vertex"], defines, profile=profile.name
            )
            fs: ShaderSource = load_source(
                shader_root / prog["fragment"], defines, profile=profile.name
            )
            report = analyze_program(vs, fs, profile)
            rep = _report_json(report, shader_root)
            validation.append(
                {
                    "program": prog_name,
                    "variant": slug,
                    "defines": defines,
                    "applicable": True,
                    **rep,
                }
            )
            if not report.ok:
                first = report.errors[0] if report.errors else None
                detail = (
                    f"{_relative_source(Path(first.file), shader_root)}:{first.line}: "
                    f"{first.rule}: {first.message}"
                    if first is not None
                    else "failed"
                )
                more = len(report.errors) - 1
                failures.append(
                    f"{prog_name} [{slug}]: {detail}" + (f" (+{more} more)" if more > 0 else "")
                )
                continue
            vrel = f"shaders/{prog_name}/{slug}{Path(prog['vertex']).suffix}"
            frel = f"shaders/{prog_name}/{slug}{Path(prog['fragment']).suffix}"
            staged += [(vrel, vs.text), (frel, fs.text)]
            entry["variants"][slug] = {
                "defines": defines,
                "requires": requires,
                "vertex": vrel,
                "fragment": frel,
                "vertex_sources": [_relative_source(p, shader_root) for p in vs.files],
                "fragment_sources": [_relative_source(p, shader_root) for p in fs.files],
            }
        programs_json[prog_name] = entry
    if failures:
        raise ShaderError(
            f"bundle for device {profile.name!r} refused: {len(failures)} shader variant(s) "
            f"fail validation: " + "; ".join(failures)
        )
    for rel, text in staged:
        w.bytes(rel, text.encode("utf-8"))
    w.json("shaders.json", {"device": profile.name, "programs": programs_json})
    w.json("validation.json", {"device": profile.name, "ok": True, "results": validation})
    return len(programs_json), n_variants, n_skipped


def _markers_from(
    markers: Iterable[MarkerEntry | str] | Mapping[str, Any] | None,
) -> list[MarkerEntry]:
    if markers is None:
        return []
    if isinstance(markers, Mapping):
        out = []
        for name, value in markers.items():
            path, size = marker_value(name, value)
            if not isinstance(path, str | os.PathLike):
                raise ConfigError(
                    f"marker {name!r}: pattern must be a pattern file path, "
                    f"got {type(path).__name__!r}"
                )
            out.append(MarkerEntry(str(name), Path(path), size))
        return out
    if isinstance(markers, str | bytes) or not isinstance(markers, Iterable):
        raise ConfigError(
            "markers must be a mapping {name: pattern} or a list of MarkerEntry objects or "
            f"NAME=PATT[:SIZE_MM] strings, got {type(markers).__name__} {brief(markers)}",
            key="markers",
            value=markers,
        )
    return [m if isinstance(m, MarkerEntry) else parse_marker_arg(m) for m in markers]


def _write_scene(w: _Writer, scene_path: Path, markers: Mapping[str, MarkerEntry]) -> None:
    """Copy the scene, rewriting OBJ and pattern paths to the bundle's own files."""
    data = load_yaml(scene_path, what="scene file", error=SceneError) or {}
    base = scene_path.parent
    if isinstance(data.get("markers"), dict):
        for name, spec in data["markers"].items():
            if isinstance(spec, dict) and str(name) in markers:
                spec["pattern"] = f"patterns/{name}.patt"
                spec["size_mm"] = markers[str(name)].size_mm
    meshes: dict[str, str] = {}
    for i, obj in enumerate(data.get("objects") or []):
        mesh = obj.get("mesh") if isinstance(obj, dict) else None
        rel = mesh if isinstance(mesh, str) else mesh.get("obj") if isinstance(mesh, dict) else None
        if not isinstance(rel, str):
            continue
        src = Path(rel) if os.path.isabs(rel) else base / rel
        key = str(src.resolve())
        if key not in meshes:
            stem, n = Path(rel).stem, 0
            target = f"meshes/{stem}.obj"
            while target in w.files:
                n += 1
                target = f"meshes/{stem}_{n}.obj"
            try:
                data_obj = read_limited(
                    src,
                    what="OBJ file",
                    limit=limits.MAX_OBJ_BYTES,
                    limit_name="MAX_OBJ_BYTES",
                    error=SceneError,
                )
            except SceneError as exc:
                raise SceneError(
                    f"{str(scene_path)!r}: objects[{i}].mesh: {exc}",
                    path=scene_path,
                    key=f"objects[{i}].mesh",
                ) from None
            w.bytes(target, data_obj)
            meshes[key] = target
        if isinstance(mesh, dict):
            mesh["obj"] = meshes[key]
        else:
            obj["mesh"] = meshes[key]
    w.bytes("scene.yaml", yaml.safe_dump(data, sort_keys=False).encode("utf-8"))


def _scene_markers(scene: Scene) -> list[MarkerEntry]:
    """The markers ``scene``'s objects are bound to, to ship with it."""
    return [
        MarkerEntry(name, scene.markers[name].pattern, scene.markers[name].size_mm)
        for name in scene.marker_names
    ]


def build_bundle(
    out: str | os.PathLike[str],
    device: Any,
    *,
    scene: str | os.PathLike[str] | None = None,
    camera: CameraParams | str | os.PathLike[str] | None = None,
    markers: Iterable[MarkerEntry | str] | Mapping[str, Any] | None = None,
    programs: str | os.PathLike[str] | None = None,
) -> BundleReport:
    """Write the asset bundle for ``device`` to ``out`` (atomically; see the module docstring).

    Parameters
    ----------
    out : path
        The bundle folder; replaced whole on success, untouched on failure. It must be new,
        empty or an unchanged previous bundle (checked before any work).
    device : str or DeviceProfile
        A profile name (``droid``, ``harmony``, ``xoom``, ...), a profile file or a profile.
    scene : path, optional
        A scene YAML; its markers and OBJ meshes are bundled with it.
    camera : CameraParams or path, optional
        Default: the bundled ``camera_para.dat`` (AndAR's).
    markers : iterable of MarkerEntry or ``"NAME=PATT[:SIZE]"``, or ``{name: path | (path, size)}``
        Markers to ship besides the scene's; default (no markers, no scene): Hiro at 80 mm.
    programs : path, optional
        A ``programs.yaml`` other than ``glsl_es/programs.yaml`` (shader paths relative to it).

    Raises
    ------
    ShaderError
        A shader variant fails validation on the device (every failure is named).
    ProfileError, FormatError, SceneError, ConfigError
        Unknown device, unreadable camera / pattern, bad scene, bad marker argument.
    FileAccessError
        ``out`` cannot be written or is a folder that is not a previous bundle
        (:func:`andar_py._io.check_output_dir` says which).
    """
    from andar_py.glsl.validate import resolve_profile
    from andar_py.scene import Scene

    dest = as_path(out, what="bundle folder", key="out")
    check_output_dir(dest, kind=OUTPUT_KIND)  # before any validation or copying
    scene_path = None if scene is None else as_path(scene, what="scene file", key="path")
    # read here: a bad scene fails before seconds of shader validation
    scene_markers = () if scene_path is None else _scene_markers(Scene.load(scene_path))
    manifest_path = (
        None if programs is None else as_path(programs, what="programs file", key="programs")
    )
    profile = resolve_profile(device)
    cam = camera if isinstance(camera, CameraParams) else _load_camera(camera)
    entries: dict[str, MarkerEntry] = {}
    for m in _markers_from(markers):
        _check_name(m.name, "markers")
        if m.name in entries:
            raise ConfigError(f"marker {m.name!r} given twice")
        entries[m.name] = m
    for m in scene_markers:  # a --marker of the same name wins
        _check_name(m.name, f"scene {str(scene_path)!r}: markers")  # it names a bundle file
        entries.setdefault(m.name, m)
    if not entries:
        from andar_py.data import data_path

        entries["hiro"] = MarkerEntry("hiro", data_path("patt.hiro"), DEFAULT_MARKER_SIZE_MM)
    patterns = {name: Pattern.load(m.pattern) for name, m in sorted(entries.items())}
    with atomic_dir(dest, kind=OUTPUT_KIND) as tmp:
        w = _Writer(tmp)
        n_prog, n_var, n_skip = _shader_files(w, profile, manifest_path)
        dev = profile.to_dict()
        dev.pop("path", None)  # a path on this machine means nothing on the phone
        w.json("device.json", dev)
        w.bytes("camera/camera_para.dat", cam.to_dat_bytes(4))
        if cam.model.artoolkit_version == 1:
            w.bytes("camera/camera_para_v1.dat", cam.to_dat_bytes(1))
        w.json("camera/camera.json", cam.to_dict())
        if scene_path is not None:
            _write_scene(w, scene_path, entries)
        marker_json = []
        for name, pattern in patterns.items():
            m = entries[name]
            rel = w.bytes(f"patterns/{name}.patt", pattern.to_text().encode("ascii"))
            marker_json.append(
                {
                    "name": name,
                    "pattern": rel,
                    "size_mm": m.size_mm,
                    "resolution": pattern.resolution,
                }
            )
        w.json("markers.json", {"markers": marker_json})
        if scene_path is not None:
            Scene.load(tmp / "scene.yaml")  # the rewritten scene must load from the bundle
        files = tuple(sorted(w.files.values(), key=lambda f: f.path))
        manifest = {
            "format": BUNDLE_FORMAT,
            "format_version": BUNDLE_FORMAT_VERSION,
            "device": profile.name,
            "andar_py": __version__,
            "files": [f.to_json() for f in files],
        }
        write_bytes_atomic(tmp / MANIFEST_NAME, _json_bytes(manifest))
    return BundleReport(dest, profile.name, files, n_prog, n_var, n_skip, tuple(sorted(entries)))


def _load_camera(camera: str | os.PathLike[str] | None) -> CameraParams:
    if camera is None:
        from andar_py.data import data_path

        return CameraParams.load(data_path("camera_para.dat"))
    return CameraParams.load(camera)


def _bundle_file(root: Path, rel: str, mpath: str, i: int) -> Path:
    """The file a manifest entry names, refusing names that leave the bundle."""
    parts = rel.split("/")
    if (
        not rel
        or rel.startswith("/")
        or "\\" in rel
        or "\0" in rel
        or any(part in ("", ".", "..") for part in parts)
        or os.path.isabs(rel)
    ):
        raise FormatError(
            f"{mpath!r}: files[{i}].path {brief(rel)} is not a relative '/'-separated path "
            "inside the bundle",
            path=mpath,
            key=f"files[{i}].path",
            value=rel,
        )
    return root.joinpath(*parts)


def _check_entry(real_root: str, p: Path, f: dict[str, Any]) -> str | None:
    """What is wrong with the bundle file ``p`` (manifest entry ``f``), or None."""
    rel = f["path"]
    try:
        st = os.lstat(p)
    except OSError:
        return f"{rel!r} is missing"
    real = os.path.realpath(p)
    if not real.startswith(real_root.rstrip(os.sep) + os.sep):
        return f"{rel!r} leads outside the bundle"
    if stat.S_ISLNK(st.st_mode) or not stat.S_ISREG(st.st_mode):
        return f"{rel!r} is not a regular file"
    size = f.get("size")
    if not isinstance(size, int) or isinstance(size, bool) or size < 0:
        return f"{rel!r}: manifest size {brief(size)} is not a byte count"
    if st.st_size != size:
        return f"{rel!r} is {st.st_size} bytes, manifest says {size}"
    with open(p, "rb") as fh:
        data = fh.read(size + 1)
    digest = _sha256(data)
    if digest != f.get("sha256"):
        return f"{rel!r} sha256 {digest} != manifest {brief(f.get('sha256'))}"
    return None


def verify_bundle(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Check a bundle against its ``manifest.json``; return the manifest.

    Only files inside the bundle are read: a manifest entry whose path is absolute, holds
    ``..`` or leads outside the bundle through a link is refused, and links and special files
    (pipes, devices) are never read.

    Raises
    ------
    ConfigError
        ``path`` is not a path.
    FormatError
        Missing or unreadable manifest, an entry naming a file outside the bundle, a listed
        file missing or not a regular file, a size or sha256 mismatch, or a file present that
        the manifest does not list (each problem named).
    """
    root = as_path(path, what="bundle folder", key="path")
    mpath = root / MANIFEST_NAME
    where = str(mpath)
    manifest = load_json(mpath, what=f"bundle {MANIFEST_NAME}")
    if not isinstance(manifest, dict) or manifest.get("format") != BUNDLE_FORMAT:
        raise FormatError(f"{where!r} is not an {BUNDLE_FORMAT!r} manifest", path=where)
    entries = manifest.get("files", [])
    if not isinstance(entries, list):
        raise FormatError(
            f"{where!r}: 'files' must be a list, got {brief(entries)}",
            path=where,
            key="files",
            value=entries,
        )
    real_root = os.path.realpath(root)
    problems: list[str] = []
    listed: set[str] = set()
    for i, f in enumerate(entries):
        if not isinstance(f, dict) or not isinstance(f.get("path"), str):
            raise FormatError(
                f"{where!r}: files[{i}] must be {{'path': str, 'sha256', 'size'}}, got {brief(f)}",
                path=where,
                key=f"files[{i}]",
                value=f,
            )
        p = _bundle_file(root, f["path"], where, i)
        listed.add(f["path"])
        problem = _check_entry(real_root, p, f)
        if problem is not None:
            problems.append(problem)
    present = {
        p.relative_to(root).as_posix() for p in root.rglob("*") if p.is_symlink() or not p.is_dir()
    } - {MANIFEST_NAME, OUTPUT_MARKER}
    for extra in sorted(present - listed):
        problems.append(f"{extra!r} is not in the manifest")
    if problems:
        raise FormatError(
            f"bundle {str(root)!r} does not match its manifest: " + "; ".join(problems),
            path=str(root),
        )
    return manifest
