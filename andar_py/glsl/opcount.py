"""Static cost of a shader stage from glslang's AST, and cycles per vertex / fragment per GPU.

What the Mali Offline Compiler or PowerVR's PVRShaderEditor print for a shader, estimated
for 2010 GPUs that have no such tool: operations are counted from the ``-i`` dump
(:mod:`andar_py.glsl.ast`) and weighted by an architecture table.

Counting rules
--------------
* Arithmetic is counted in scalar component-operations (a ``vec3`` add is 3), split by
  precision, and in vector instructions (one per AST operation).
* Built-ins expand to what they cost: ``normalize(vec3)`` = a 3-wide dot, one reciprocal
  square root and a 3-wide multiply; ``pow`` = ``exp2(log2(x) * y)``; a divide = a
  reciprocal and a multiply; matrix × vector = columns × rows multiply-adds.
* Special functions (rcp, rsq, sqrt, exp2, log2, sin, cos, ...) are counted per component.
* Texture lookups are counted, and *dependent* ones (coordinate not a plain varying)
  separately: SGX prefetches non-dependent reads before the shader runs.
* Calls are inlined (cost of the callee at each call site); a loop costs its body times
  its trip count when the ``for`` has the Appendix A form with constant bounds (else one
  trip, flagged); an ``if`` / ``?:`` costs its condition plus the longer branch (the
  longest path, as malioc reports it).

Architectures (cycles per pipe; reference/rendering.md §4, reference/devices.md §3)
-------------------------------------------------------------------------------------
``usse`` — PowerVR SGX530 (Droid): unified USSE pipes; a pipe issues about one scalar
fp32 MAD, a 2-wide fp16 or a 4-wide lowp operation per clock (AnandTech via devices.md
[S27]; "SGX USSE is roughly one vec4 lowp, or a scalar fp32 MAD, per cycle", rendering.md
§4), so highp costs 1, mediump 0.5, lowp 0.25 cycles per component. Special functions
4 cycles per component, a texture read 1 cycle to issue plus 2 when dependent (rendering.md
§4 "textureCube about 1 cycle plus latency, normalize 3-4 cycles"). ALU and texture issue
share the pipe, so they add.

``fp20`` — NVIDIA Tegra 2 ULP GeForce (Harmony, Xoom): 4 non-unified pixel units with one
FP20 MAD per clock each (AnandTech [S8]), every precision at FP20, so 1 cycle per component;
special functions 2 cycles per component; separate texture units, so the fragment cost is
max(arithmetic, texture). Vertex units are FP32 vec4: 1 cycle per vector instruction.

``vec4`` — a generic vec4 SIMD pipe (desktop, es2-minimum): 1 cycle per vector instruction,
1 per special-function component, texture 1 cycle, max(arithmetic, texture).

These are estimates for budgeting (no published per-instruction tables exist for these
GPUs); the device cost model calibrates its constants against the paper's frame rates.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from .ast import AstNode, GlslType, StageAst, callee

__all__ = [
    "ARCHITECTURES",
    "Architecture",
    "OpCounts",
    "StageCost",
    "architecture_for",
    "count_ops",
    "stage_cost",
]

DEFAULT_LOOP_TRIPS = 1  # trips assumed for a loop whose bounds cannot be read


@dataclass(frozen=True)
class OpCounts:
    """Static operation counts of one stage (along the longest path).

    Attributes
    ----------
    alu_lowp, alu_mediump, alu_highp : float
        Scalar component-operations by precision.
    alu_instructions : float
        Vector instructions (one per arithmetic AST operation or expanded built-in step).
    special : float
        Special-function component-operations (rcp, rsq, sqrt, exp2, log2, sin, ...).
    texture : float
        Texture lookups.
    texture_dependent : float
        Of which dependent (coordinate computed in the shader).
    discard : bool
        The stage can ``discard`` (disables hidden-surface removal on a tiler).
    bounded : bool
        False when a loop's trip count could not be read (counted as one trip).
    """

    alu_lowp: float = 0.0
    alu_mediump: float = 0.0
    alu_highp: float = 0.0
    alu_instructions: float = 0.0
    special: float = 0.0
    texture: float = 0.0
    texture_dependent: float = 0.0
    discard: bool = False
    bounded: bool = True

    @property
    def alu(self) -> float:
        """All scalar arithmetic component-operations."""
        return self.alu_lowp + self.alu_mediump + self.alu_highp

    def __add__(self, other: OpCounts) -> OpCounts:
        return OpCounts(
            self.alu_lowp + other.alu_lowp,
            self.alu_mediump + other.alu_mediump,
            self.alu_highp + other.alu_highp,
            self.alu_instructions + other.alu_instructions,
            self.special + other.special,
            self.texture + other.texture,
            self.texture_dependent + other.texture_dependent,
            self.discard or other.discard,
            self.bounded and other.bounded,
        )

    def scaled(self, k: float) -> OpCounts:
        return OpCounts(
            self.alu_lowp * k,
            self.alu_mediump * k,
            self.alu_highp * k,
            self.alu_instructions * k,
            self.special * k,
            self.texture * k,
            self.texture_dependent * k,
            self.discard,
            self.bounded,
        )

    def weight(self) -> float:
        """A scalar size used to pick the longer branch."""
        return self.alu + 4 * self.special + 4 * self.texture

    def to_json(self) -> dict[str, Any]:
        return {
            "alu": self.alu,
            "alu_lowp": self.alu_lowp,
            "alu_mediump": self.alu_mediump,
            "alu_highp": self.alu_highp,
            "alu_instructions": self.alu_instructions,
            "special": self.special,
            "texture": self.texture,
            "texture_dependent": self.texture_dependent,
            "discard": self.discard,
            "bounded": self.bounded,
        }


@dataclass(frozen=True)
class Architecture:
    """Cycle weights of one shader-core family (per pipe, per vertex or fragment).

    ``alu_per_component`` maps precision → cycles per scalar component-op, or is empty when
    the pipe is vec4 SIMD (then ``alu_per_instruction`` applies); ``texture_shares_pipe``
    says whether ALU and texture cycles add (True) or overlap (max).
    """

    name: str
    description: str
    fragment_alu_per_component: Mapping[str, float] = field(default_factory=dict)
    vertex_alu_per_component: Mapping[str, float] = field(default_factory=dict)
    alu_per_instruction: float = 1.0
    special_per_component: float = 1.0
    texture_issue: float = 1.0
    texture_dependent_extra: float = 0.0
    texture_shares_pipe: bool = False


ARCHITECTURES: dict[str, Architecture] = {
    "usse": Architecture(
        name="usse",
        description="PowerVR SGX5 USSE (unified, scalar fp32 / 2-wide fp16 / 4-wide lowp)",
        fragment_alu_per_component={"highp": 1.0, "mediump": 0.5, "lowp": 0.25},
        vertex_alu_per_component={"highp": 1.0, "mediump": 1.0, "lowp": 1.0},
        special_per_component=4.0,
        texture_issue=1.0,
        texture_dependent_extra=2.0,
        texture_shares_pipe=True,
    ),
    "fp20": Architecture(
        name="fp20",
        description="NVIDIA Tegra 2 ULP GeForce (FP20 pixel MAD units, FP32 vec4 vertex units)",
        fragment_alu_per_component={"highp": 1.0, "mediump": 1.0, "lowp": 1.0},
        vertex_alu_per_component={},
        special_per_component=2.0,
        texture_issue=1.0,
        texture_dependent_extra=1.0,
        texture_shares_pipe=False,
    ),
    "vec4": Architecture(
        name="vec4",
        description="generic vec4 SIMD shader pipe",
        special_per_component=1.0,
        texture_issue=1.0,
        texture_shares_pipe=False,
    ),
}


def architecture_for(profile: Any) -> Architecture:
    """The :class:`Architecture` of a device profile (from its GPU name)."""
    gpu = str(getattr(profile, "gpu_name", "") or "").lower()
    name = str(getattr(profile, "name", profile) or "").lower()
    if "sgx" in gpu or "powervr" in gpu or name == "droid":
        return ARCHITECTURES["usse"]
    if "tegra" in gpu or "geforce" in gpu or name in ("harmony", "xoom"):
        return ARCHITECTURES["fp20"]
    return ARCHITECTURES["vec4"]


@dataclass(frozen=True)
class StageCost:
    """Estimated cycles of one stage on one architecture."""

    counts: OpCounts
    architecture: str
    arithmetic_cycles: float
    texture_cycles: float
    cycles: float

    def to_json(self) -> dict[str, Any]:
        return {
            "architecture": self.architecture,
            "arithmetic_cycles": self.arithmetic_cycles,
            "texture_cycles": self.texture_cycles,
            "cycles": self.cycles,
            "counts": self.counts.to_json(),
        }


# --------------------------------------------------------------------------- counting

# Per component of the result: (alu ops, special ops); per node: extra alu instructions.
_PER_COMPONENT: dict[str, tuple[float, float]] = {
    "add": (1, 0),
    "subtract": (1, 0),
    "component-wise multiply": (1, 0),
    "vector-scale": (1, 0),
    "Negate value": (1, 0),
    "add second child into first child": (1, 0),
    "subtract second child into first child": (1, 0),
    "multiply second child into first child": (1, 0),
    "vector scale second child into first child": (1, 0),
    "divide": (1, 1),
    "divide second child into first child": (1, 1),
    "Absolute value": (1, 0),
    "Sign": (1, 0),
    "Floor": (1, 0),
    "Ceiling": (1, 0),
    "Fraction": (1, 0),
    "min": (1, 0),
    "max": (1, 0),
    "clamp": (2, 0),
    "mix": (2, 0),
    "step": (1, 0),
    "smoothstep": (5, 0),
    "mod": (3, 1),
    "pow": (1, 2),
    "exp": (1, 1),
    "log": (1, 1),
    "exp2": (0, 1),
    "log2": (0, 1),
    "sqrt": (0, 1),
    "inverse sqrt": (0, 1),
    "sine": (0, 1),
    "cosine": (0, 1),
    "tangent": (1, 2),
    "arc sine": (4, 2),
    "arc cosine": (4, 2),
    "arc tangent": (4, 2),
    "radians": (1, 0),
    "degrees": (1, 0),
    "Convert int to float": (1, 0),
    "Convert float to int": (1, 0),
    "Convert bool to float": (1, 0),
    "Convert float to bool": (1, 0),
    "Compare Less Than": (1, 0),
    "Compare Greater Than": (1, 0),
    "Compare Less Than or Equal": (1, 0),
    "Compare Greater Than or Equal": (1, 0),
    "Compare Equal": (1, 0),
    "Compare Not Equal": (1, 0),
    "Equal": (1, 0),
    "NotEqual": (1, 0),
    "LessThan": (1, 0),
    "GreaterThan": (1, 0),
    "LessThanEqual": (1, 0),
    "GreaterThanEqual": (1, 0),
    "logical-and": (1, 0),
    "logical-or": (1, 0),
    "logical-xor": (1, 0),
    "Negate conditional": (1, 0),
    "any": (1, 0),
    "all": (1, 0),
    "Post-Increment": (1, 0),
    "Post-Decrement": (1, 0),
    "Pre-Increment": (1, 0),
    "Pre-Decrement": (1, 0),
    "dPdx": (1, 0),
    "dPdy": (1, 0),
    "fwidth": (3, 0),
}

_FREE = {
    "move second child to first child",
    "vector swizzle",
    "direct index",
    "direct index for structure",
    "indirect index",
    "Constant:",
    "Sequence",
    "Function Parameters: ",
    "Comma",
}


def _width(node: AstNode) -> int:
    t = node.type
    if t is None:
        return 1
    return max(t.components, 1)


def _arg_width(node: AstNode, index: int = 0) -> int:
    if len(node.children) > index:
        return _width(node.children[index])
    return _width(node)


def _precision(node: AstNode, default: str) -> str:
    t = node.type
    p = t.precision if t is not None else ""
    if p:
        return p
    for child in node.children:
        ct = child.type
        if ct is not None and ct.precision:
            return ct.precision
    return default


_ZERO = OpCounts()
_KILL = OpCounts(alu_instructions=1.0, discard=True)


def _total(parts: list[OpCounts]) -> OpCounts:
    """The sum of ``parts`` (one object, not one per addition)."""
    nonzero = [p for p in parts if p is not _ZERO]
    if not nonzero:
        return _ZERO
    if len(nonzero) == 1:
        return nonzero[0]
    return OpCounts(
        sum(p.alu_lowp for p in nonzero),
        sum(p.alu_mediump for p in nonzero),
        sum(p.alu_highp for p in nonzero),
        sum(p.alu_instructions for p in nonzero),
        sum(p.special for p in nonzero),
        sum(p.texture for p in nonzero),
        sum(p.texture_dependent for p in nonzero),
        any(p.discard for p in nonzero),
        all(p.bounded for p in nonzero),
    )


class _Counter:
    """Counts a stage's operations without recursion (any AST depth is safe).

    Functions are costed callees first (a post-order of the static call graph; a call that
    closes a cycle — recursion, a link error anyway — costs nothing), each body by an
    explicit-stack post-order walk.
    """

    def __init__(self, ast: StageAst, stage: str) -> None:
        self.ast = ast
        self.functions = ast.functions()
        self.default_precision = "highp" if stage == "vertex" else "mediump"
        self.memo: dict[str, OpCounts] = {}
        self.varyings = {v.name for v in ast.variables if v.storage in ("varying_in", "attribute")}

    def alu(self, node: AstNode, components: float, instructions: float = 1.0) -> OpCounts:
        p = _precision(node, self.default_precision)
        if p == "lowp":
            return OpCounts(alu_lowp=components, alu_instructions=instructions)
        if p == "highp":
            return OpCounts(alu_highp=components, alu_instructions=instructions)
        return OpCounts(alu_mediump=components, alu_instructions=instructions)

    def function(self, name: str) -> OpCounts:
        """Cost of function ``name`` (glslang's mangled name, ``"main("``), calls inlined."""
        if name not in self.functions:
            return _ZERO
        for fname in self._call_order(name):
            if fname not in self.memo:
                self.memo[fname] = self._body(self.functions[fname])
        return self.memo[name]

    def _call_order(self, root: str) -> list[str]:
        calls = self.ast.call_graph
        order: list[str] = []
        seen = {root}
        stack = [(root, iter(calls.get(root, [])))]
        while stack:
            fname, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                order.append(fname)
                stack.pop()
            elif nxt not in seen:
                seen.add(nxt)
                stack.append((nxt, iter(calls.get(nxt, []))))
        return order

    def _body(self, definition: AstNode) -> OpCounts:
        values: dict[int, OpCounts] = {}
        stack: list[tuple[AstNode, bool]] = [(c, False) for c in reversed(definition.children)]
        while stack:
            node, done = stack.pop()
            if not done:
                text = node.text
                if text.startswith("Function Definition: "):
                    values[id(node)] = _ZERO
                elif text.startswith("Branch: Kill"):
                    values[id(node)] = _KILL
                else:
                    stack.append((node, True))
                    stack.extend((c, False) for c in reversed(node.children))
                continue
            values[id(node)] = self._combine(node, [values[id(c)] for c in node.children])
        return _total([values[id(c)] for c in definition.children])

    def _combine(self, node: AstNode, parts: list[OpCounts]) -> OpCounts:
        text = node.text
        called = callee(node)
        if called is not None:
            return _total([*parts, self.memo.get(called, _ZERO)])
        op = node.op
        if op == "Test condition and select":
            return self.select(node, parts)
        if op.startswith("Loop with condition"):
            return self.loop(node, parts)
        if text.startswith("Branch:"):
            return _total(parts)
        if op.startswith("texture"):
            return _total([*parts, self.texture(node)])
        if op.startswith("Construct") or op in _FREE or op == "symbol":
            return _total(parts)
        return _total([*parts, self.builtin(node, op)])

    def builtin(self, node: AstNode, op: str) -> OpCounts:
        n = _width(node)
        if op in _PER_COMPONENT:
            a, s = _PER_COMPONENT[op]
            cost = self.alu(node, a * n) if a else OpCounts(alu_instructions=1.0)
            return cost + OpCounts(special=s * n)
        if op == "dot-product":
            return self.alu(node, _arg_width(node))
        if op == "normalize":
            k = _arg_width(node)
            return self.alu(node, 2 * k, 2.0) + OpCounts(special=1.0)
        if op == "length":
            return self.alu(node, _arg_width(node)) + OpCounts(special=1.0)
        if op == "distance":
            k = _arg_width(node)
            return self.alu(node, 2 * k, 2.0) + OpCounts(special=1.0)
        if op == "reflect":
            return self.alu(node, 3 * n, 3.0)
        if op == "refract":
            return self.alu(node, 3 * n + 6, 5.0) + OpCounts(special=1.0)
        if op == "face-forward":
            return self.alu(node, 2 * n, 2.0)
        if op == "cross-product":
            return self.alu(node, 6, 2.0)
        if op in ("matrix-times-vector", "vector-times-matrix"):
            k = _arg_width(node, 1 if op == "matrix-times-vector" else 0)
            return self.alu(node, n * k, float(k))
        if op in ("matrix-multiply", "matrix multiply second child into first child"):
            t = node.type or GlslType("float", rows=4, cols=4)
            return self.alu(node, t.rows * t.cols * t.rows, float(t.cols * t.rows))
        if op in ("matrix-scale", "matrix scale second child into first child"):
            return self.alu(node, n, 1.0)
        return _ZERO

    def texture(self, node: AstNode) -> OpCounts:
        coord = node.children[1] if len(node.children) > 1 else None
        dependent = not (coord is not None and coord.symbol in self.varyings)
        extra = len(node.children) > 2 and node.op in ("textureProj", "texture")
        cost = OpCounts(texture=1.0, texture_dependent=1.0 if dependent else 0.0)
        if node.op.startswith("textureProj"):
            # the divide by q is done by the shader on ES 2.0 hardware of this era
            cost = cost + self.alu(node, 2, 1.0) + OpCounts(special=1.0)
        if extra:
            cost = cost + OpCounts(alu_instructions=1.0)  # LOD bias
        return cost

    def select(self, node: AstNode, parts: list[OpCounts]) -> OpCounts:
        # glslang prints "Condition" / "true case" / "false case" as labels *beside* the
        # nodes they introduce, at the same depth.
        sections = _sections_of(node, parts)
        cond = _total(sections.get("Condition", []))
        branches = [_total(sections[k]) for k in ("true case", "false case") if k in sections]
        longest = max(branches, key=OpCounts.weight) if branches else _ZERO
        # a real branch or a select costs one instruction
        return cond + longest + OpCounts(alu_instructions=1.0)

    def loop(self, node: AstNode, parts: list[OpCounts]) -> OpCounts:
        sections = _sections_of(node, parts)
        per_trip = _total(
            sections.get("Loop Body", [])
            + sections.get("Loop Condition", [])
            + sections.get("Loop Terminal Expression", [])
        )
        trips = getattr(node, "_trips", None)
        if trips is None:
            return replace(per_trip.scaled(DEFAULT_LOOP_TRIPS), bounded=False)
        return per_trip.scaled(trips)


def _sections_of(node: AstNode, parts: list[OpCounts]) -> dict[str, list[OpCounts]]:
    """The costs of a node's children grouped under the label line before them."""
    out: dict[str, list[OpCounts]] = {}
    current = ""
    for child, cost in zip(node.children, parts):
        if child.text in _LABELS:
            current = child.text
            out.setdefault(current, [])
        else:
            out.setdefault(current, []).append(cost)
    return out


_LABELS = {
    "Condition",
    "true case",
    "false case",
    "Loop Condition",
    "Loop Body",
    "Loop Terminal Expression",
}


def _sections(node: AstNode) -> dict[str, list[AstNode]]:
    """Children grouped under the label line that precedes them."""
    out: dict[str, list[AstNode]] = {}
    current = ""
    for child in node.children:
        if child.text in _LABELS:
            current = child.text
            out.setdefault(current, [])
        else:
            out.setdefault(current, []).append(child)
    return out


def _constant(node: AstNode) -> float | None:
    if node.text != "Constant:" or not node.children:
        return None
    try:
        return float(node.children[0].text.split()[0])
    except ValueError:
        return None


def _annotate_loops(root: AstNode) -> None:
    """Attach trip counts (``_trips``) to Appendix A ``for`` loops; init is the previous sibling."""
    for node in root.walk():
        prev: AstNode | None = None
        for child in node.children:
            if child.op.startswith("Loop with condition tested first"):
                child._trips = _trip_count(prev, child)  # type: ignore[attr-defined]
            prev = child


def _trip_count(init: AstNode | None, loop: AstNode) -> float | None:
    parts = _sections(loop)
    cond_nodes = parts.get("Loop Condition", [])
    term_nodes = parts.get("Loop Terminal Expression", [])
    if not cond_nodes or not term_nodes:
        return None
    cond = cond_nodes[0]
    if len(cond.children) != 2:
        return None
    index = cond.children[0].symbol
    limit = _constant(cond.children[1])
    if index is None or limit is None:
        return None
    start = None
    if init is not None:
        for n in init.walk():
            if (
                n.op == "move second child to first child"
                and len(n.children) == 2
                and n.children[0].symbol == index
            ):
                start = _constant(n.children[1])
    if start is None:
        return None
    step = None
    term = term_nodes[0]
    if term is not None:
        if term.op in ("Post-Increment", "Pre-Increment"):
            step = 1.0
        elif term.op in ("Post-Decrement", "Pre-Decrement"):
            step = -1.0
        elif term.op == "add second child into first child" and len(term.children) == 2:
            step = _constant(term.children[1])
        elif term.op == "subtract second child into first child" and len(term.children) == 2:
            k = _constant(term.children[1])
            step = -k if k is not None else None
    if not step:
        return None
    op = cond.op
    span = limit - start
    if op in ("Compare Less Than", "Compare Greater Than"):
        trips = math.ceil(span / step)
    elif op in ("Compare Less Than or Equal", "Compare Greater Than or Equal"):
        trips = math.floor(span / step) + 1
    elif op == "Compare Not Equal":
        trips = math.ceil(span / step)
    else:
        return None
    return float(max(trips, 0))


def count_ops(ast: StageAst, stage: str) -> OpCounts:
    """Operation counts of ``main()`` (calls inlined, longest path) of a parsed stage.

    The counts depend on the stage alone (not on a profile), so they are kept on ``ast``.
    """
    memo: dict[str, OpCounts] = ast.__dict__.setdefault("_op_counts", {})
    if stage not in memo:
        _annotate_loops(ast.root)
        memo[stage] = _Counter(ast, stage).function("main(")
    return memo[stage]


def stage_cost(counts: OpCounts, arch: Architecture, stage: str) -> StageCost:
    """Turn :class:`OpCounts` into cycles per vertex / fragment on ``arch``."""
    table = (
        arch.fragment_alu_per_component if stage == "fragment" else arch.vertex_alu_per_component
    )
    if table:
        alu = (
            counts.alu_lowp * table.get("lowp", 1.0)
            + counts.alu_mediump * table.get("mediump", 1.0)
            + counts.alu_highp * table.get("highp", 1.0)
        )
    else:
        alu = counts.alu_instructions * arch.alu_per_instruction
    arithmetic = alu + counts.special * arch.special_per_component
    tex = (
        counts.texture * arch.texture_issue
        + counts.texture_dependent * arch.texture_dependent_extra
    )
    total = arithmetic + tex if arch.texture_shares_pipe else max(arithmetic, tex)
    return StageCost(counts, arch.name, round(arithmetic, 3), round(tex, 3), round(total, 3))
