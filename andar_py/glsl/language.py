"""The GLSL ES 1.00 rules the validator checks itself, because glslang gets them wrong or skips
them (each cites its section; :mod:`andar_py.glsl.glslang` says what glslang is given).

Per stage:

* :func:`check_version` — §3.4: a shader without ``#version`` is a GLSL ES 1.00 shader (an
  ``info`` note, never an error);
* :func:`check_signatures` — §6.1.1: "Structure declarations are not permitted as part of
  parameter declarations or return type declarations";
* :func:`warn_hidden_parameters` — §4.2.2: a function body is a scope nested inside the
  definition, so a body declaration may hide a parameter; GLSL ES 3.00, WebGL and Mesa make
  them one scope and reject it, so it is a ``warning`` (portability), never an error;
* :func:`check_entry_point` — §6.1: each stage has a ``void main()``;
* :func:`check_recursion` — §6.1: "Static and dynamic recursion is not allowed" (a cycle in the
  static call graph);
* :func:`check_fragment_outputs` — §7.2: a fragment shader statically assigns
  ``gl_FragColor`` or elements of ``gl_FragData``, never both (in any function, called or not);
* :func:`note_prefix_loops` — Appendix A §4 lists ``loop_index++`` / ``--``; a prefix ``++i``
  steps the index the same way, and is reported as ``info``.

Across the stages (link time):

* :func:`check_varyings` — §4.3.5: a varying the fragment shader reads is declared by the vertex
  shader, with the same type (precision need not match);
* :func:`check_invariance` — §4.6.4: the invariance of a varying declared in both stages
  matches; ``gl_FragCoord`` / ``gl_PointCoord`` may be invariant only if ``gl_Position`` /
  ``gl_PointSize`` are; ``gl_FrontFacing`` can never be declared invariant. ``#pragma STDGL
  invariant(all)`` makes a stage's *outputs* invariant (§4.6.1), so in a vertex shader it makes
  every varying and ``gl_Position`` / ``gl_PointSize`` invariant, and in a fragment shader it
  changes no varying;
* :func:`check_uniforms` — §4.2.4 and §4.3.4: uniforms of the same name have the same type in
  both stages (structures: the same name, member names and member types, recursively) and
  the same precision. GLSL ES 1.00 leaves room on the precision of a uniform that only one
  stage uses; Mesa links it (with a warning), and real Android apps rely on it, so a precision
  mismatch is an error when both stages statically use the uniform and a warning otherwise.
"""

from __future__ import annotations

from ..profiles.rules import Rule
from .ast import StageAst
from .declarations import StageDeclarations, StructType
from .glslang import GlslangInput
from .preprocessor import Preprocessed
from .report import Collector, Phase, Severity

__all__ = [
    "check_entry_point",
    "check_fragment_outputs",
    "check_invariance",
    "check_recursion",
    "check_signatures",
    "check_uniforms",
    "check_varyings",
    "check_version",
    "note_prefix_loops",
    "warn_hidden_parameters",
]


def check_version(out: Collector, stage: str, pp: Preprocessed) -> None:
    """§3.4: no ``#version`` means version 1.00 (``info``, so the user knows how it was read)."""
    if pp.version is None and pp.ok:
        first = pp.tokens[0] if pp.tokens else None
        loc = (first.string, first.line) if first is not None else None
        out.add(
            stage,
            loc,
            Rule.VERSION,
            "no #version directive: validated as GLSL ES 1.00, as §3.4 specifies",
            Severity.INFO,
        )


def note_prefix_loops(out: Collector, stage: str, inp: GlslangInput) -> None:
    for loc in inp.prefix_loops:
        out.add(
            stage,
            loc,
            Rule.LOOP,
            "for loop steps its index with a prefix ++/--: Appendix A §4 spells the loop "
            "expression loop_index++ / loop_index--; the prefix form counts the same iterations "
            "and GLES drivers, ANGLE and the conformance tests accept it",
            Severity.INFO,
        )


def check_signatures(out: Collector, stage: str, decls: StageDeclarations) -> None:
    for found in decls.signature_structs:
        out.add(
            stage,
            (found.string, found.line),
            Rule.STRUCT_IN_SIGNATURE,
            f"structure declared in the {found.where} of {found.function!r}: §6.1.1 does not "
            f"permit structure declarations in parameter or return type declarations (declare "
            f"the struct at global scope first)",
        )


def warn_hidden_parameters(out: Collector, stage: str, decls: StageDeclarations) -> None:
    """§4.2.2: a body declaration may hide a parameter in 1.00, but not everywhere it will run."""
    for found in decls.hidden_parameters:
        out.add(
            stage,
            (found.string, found.line),
            Rule.PARAMETER_HIDDEN,
            f"{found.name!r} declared in the outermost scope of {found.function}()'s body hides "
            f"its parameter: valid GLSL ES 1.00 (§4.2.2: the body is a nested scope; dEQP "
            f"expects it to build), but GLSL ES 3.00, WebGL and Mesa's compiler reject it; "
            f"rename one of them to be portable",
            Severity.WARNING,
        )


def check_entry_point(out: Collector, stage: str, ast: StageAst) -> None:
    if "main(" not in ast.functions():
        out.add(
            stage,
            None,
            Rule.ENTRY_POINT,
            f"the {stage} shader has no 'void main()' (§6.1: both stages must define main)",
            phase=Phase.LINK,
        )


_ASSIGNING = (
    "child into first child",
    "move second child to first child",
    "-Increment",
    "-Decrement",
)
_LVALUE_STEPS = ("direct index", "indirect index", "vector swizzle", "direct index for structure")


def check_fragment_outputs(out: Collector, ast: StageAst) -> None:
    """§7.2: static assignments to both ``gl_FragColor`` and ``gl_FragData``."""
    first: dict[str, tuple[int, int]] = {}
    for top in ast.root.children:
        for node in top.walk():
            if not node.children or not any(k in node.op for k in _ASSIGNING):
                continue
            target = node.children[0]
            while target.op in _LVALUE_STEPS and target.children:
                target = target.children[0]
            name = target.symbol
            if name in ("gl_FragColor", "gl_FragData") and name not in first:
                first[name] = (node.string, node.line)
    if len(first) == 2:
        out.add(
            "fragment",
            max(first.values()),
            Rule.FRAGMENT_OUTPUTS,
            "the fragment shader assigns both gl_FragColor and gl_FragData: §7.2 allows one "
            "or the other (static assignments count, even in code that never runs)",
        )


def check_recursion(out: Collector, stage: str, ast: StageAst) -> None:
    """A cycle in the static call graph (iterative depth-first search)."""
    functions = ast.functions()
    graph = ast.call_graph
    state: dict[str, int] = {}  # 1: on the stack, 2: done
    for start in graph:
        if state.get(start):
            continue
        stack: list[tuple[str, int]] = [(start, 0)]
        path = [start]
        state[start] = 1
        while stack:
            name, index = stack[-1]
            if index < len(graph[name]):
                stack[-1] = (name, index + 1)
                callee = graph[name][index]
                if state.get(callee) == 1:
                    cycle = [*path[path.index(callee) :], callee]
                    pretty = " -> ".join(c.split("(")[0] for c in cycle)
                    node = functions[callee]
                    out.add(
                        stage,
                        (node.string, node.line),
                        Rule.RECURSION,
                        f"static recursion {pretty}: §6.1 allows no recursion",
                    )
                    return
                if not state.get(callee):
                    state[callee] = 1
                    stack.append((callee, 0))
                    path.append(callee)
            else:
                state[name] = 2
                stack.pop()
                path.pop()


def check_varyings(out: Collector, vs: StageAst, fs: StageAst) -> None:
    declared = {v.name: v for v in vs.variables if v.storage == "varying_out"}
    vertex_name = out.sources["vertex"].name
    for v in fs.variables:
        if v.storage != "varying_in" or not v.used:
            continue
        if v.name not in declared:
            out.add(
                "fragment",
                v.first_line,
                Rule.VARYING_UNDECLARED,
                f"varying {v.name!r} ({v.type.describe()}) is read by the fragment shader but "
                f"not declared by the vertex shader {vertex_name!r} (§4.3.5)",
                phase=Phase.LINK,
            )
            continue
        vt = declared[v.name].type
        if (vt.base, vt.rows, vt.cols, vt.array) != (
            v.type.base,
            v.type.rows,
            v.type.cols,
            v.type.array,
        ):
            out.add(
                "fragment",
                v.first_line,
                Rule.VARYING_TYPE,
                f"varying {v.name!r} is {v.type.glsl_name} here but {vt.glsl_name} in "
                f"{vertex_name!r} (§4.3.5: the types must match)",
                phase=Phase.LINK,
            )


def _invariant(decls: StageDeclarations, name: str, pp: Preprocessed, output: bool) -> bool:
    if output and pp.invariant_all is not None:
        return True
    if name in decls.invariant_names:
        return True
    found = decls.find(name, "varying")
    return found is not None and found.invariant


def check_invariance(
    out: Collector,
    decls: dict[str, StageDeclarations],
    pps: dict[str, Preprocessed],
) -> None:
    """§4.6.4, plus the single-stage rule on ``gl_FrontFacing``."""
    fdecls = decls.get("fragment")
    if fdecls is not None and "gl_FrontFacing" in fdecls.invariant_names:
        out.add(
            "fragment",
            fdecls.invariant_names["gl_FrontFacing"],
            Rule.INVARIANCE,
            "gl_FrontFacing cannot be declared invariant (§4.6.4: its invariance is that of "
            "gl_Position)",
        )
    vdecls = decls.get("vertex")
    if vdecls is None or fdecls is None:
        return
    vpp, fpp = pps["vertex"], pps["fragment"]
    for fd in fdecls.declarations:
        if fd.storage != "varying" or vdecls.find(fd.name, "varying") is None:
            continue
        v_inv = _invariant(vdecls, fd.name, vpp, output=True)
        f_inv = _invariant(fdecls, fd.name, fpp, output=False)
        if v_inv != f_inv:
            where = "vertex" if v_inv else "fragment"
            out.add(
                "fragment",
                (fd.string, fd.line),
                Rule.INVARIANCE,
                f"varying {fd.name!r} is invariant in the {where} shader only: §4.6.4 requires "
                f"the invariance of a varying declared in both stages to match",
                phase=Phase.LINK,
            )
    for fragment_name, vertex_name in (
        ("gl_FragCoord", "gl_Position"),
        ("gl_PointCoord", "gl_PointSize"),
    ):
        if fragment_name in fdecls.invariant_names and not _invariant(
            vdecls, vertex_name, vpp, output=True
        ):
            out.add(
                "fragment",
                fdecls.invariant_names[fragment_name],
                Rule.INVARIANCE,
                f"{fragment_name} is declared invariant but the vertex shader's {vertex_name} "
                f"is not: §4.6.4 allows it only if {vertex_name} is invariant",
                phase=Phase.LINK,
            )


def _type_text(
    type_name: str, decls: StageDeclarations, with_precision: bool, depth: int = 0
) -> str:
    """A canonical spelling of a type: structures by name, member names and types."""
    struct: StructType | None = decls.structs.get(type_name)
    if struct is None or depth > 16:
        return type_name
    members = ", ".join(
        f"{(m.precision + ' ') if with_precision and m.precision else ''}"
        f"{_type_text(m.type_name, decls, with_precision, depth + 1)} {m.name}"
        + (f"[{m.array}]" if m.array else "")
        for m in struct.members
    )
    return f"struct {struct.name} {{{members}}}"


def check_uniforms(
    out: Collector,
    decls: dict[str, StageDeclarations],
    asts: dict[str, StageAst],
) -> None:
    """§4.2.4 / §4.3.4: one type and one precision per uniform name across the stages."""
    vdecls, fdecls = decls.get("vertex"), decls.get("fragment")
    if vdecls is None or fdecls is None:
        return
    used = {
        stage: {v.name for v in ast.variables if v.storage == "uniform" and v.used}
        for stage, ast in asts.items()
    }
    for fd in fdecls.declarations:
        if fd.storage != "uniform":
            continue
        vd = vdecls.find(fd.name, "uniform")
        if vd is None:
            continue
        vtype = _type_text(vd.type_name, vdecls, False) + (f"[{vd.array}]" if vd.array else "")
        ftype = _type_text(fd.type_name, fdecls, False) + (f"[{fd.array}]" if fd.array else "")
        if vtype != ftype:
            out.add(
                "fragment",
                (fd.string, fd.line),
                Rule.UNIFORM_MISMATCH,
                f"uniform {fd.name!r} is {ftype} here but {vtype} in the vertex shader: §4.2.4 "
                f"requires the same type in both stages",
                phase=Phase.LINK,
            )
            continue
        vprec = vd.precision + " " + _type_text(vd.type_name, vdecls, True)
        fprec = fd.precision + " " + _type_text(fd.type_name, fdecls, True)
        if vprec != fprec:
            both = fd.name in used.get("vertex", set()) and fd.name in used.get("fragment", set())
            message = (
                f"uniform {fd.name!r} has precision {fprec.strip()!r} here but "
                f"{vprec.strip()!r} in the vertex shader: §4.3.4 requires the precisions to "
                f"match"
            )
            if both:
                out.add(
                    "fragment",
                    (fd.string, fd.line),
                    Rule.UNIFORM_MISMATCH,
                    message,
                    phase=Phase.LINK,
                )
            else:
                out.add(
                    "fragment",
                    (fd.string, fd.line),
                    Rule.UNIFORM_MISMATCH,
                    message + " (linked anyway: at most one stage uses it, as Mesa allows)",
                    Severity.WARNING,
                    Phase.LINK,
                )
