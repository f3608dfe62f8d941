"""Rendering plans and explanations for people: the thesis's 8-row tables, traces, Graphviz."""

from __future__ import annotations

from .answers import Grasp, HandOver
from .kb import display_path
from .strategies import Plan


def plan_table(strategy, step_names: dict[int, str]) -> list[str]:
    """A strategy as the thesis prints it (Table 4.1): sequence step and strategy implemented."""
    width = max(len(f"{n}) {name}") for n, name in step_names.items())
    lines = [f"  {'MANIPULATION SEQUENCE'.ljust(width)}  STRATEGY IMPLEMENTED"]
    for step in strategy.steps:
        label = f"{step.step}) {step_names.get(step.step, '')}"
        detail = ""
        if isinstance(step.value, Grasp):
            detail = f"  (at {target_words(step.value.target)})"
        elif isinstance(getattr(step.value, "mode", None), HandOver):   # the receiving robot's grasp
            detail = f"  (at {target_words(step.value.mode.grasp.target)})"
        lines.append(f"  {label.ljust(width)}  {step.text}{detail}")
    return lines


def target_words(target) -> str:
    """A grasp target in words."""
    text = str(target)
    if text.startswith("lateral("):
        return {"lateral(front)": "the faces met from the front", "lateral(side)": "the faces met from the side",
                "lateral(any)": "two opposite faces"}.get(text, text)
    if text.startswith("part("):
        return "the " + text[5:-1].replace("_", " ")
    return {"top": "the top", "ends": "one end, then the other"}.get(text, text)


def scene_words(plan: Plan) -> str:
    """The plan's scene in one line."""
    return scene_text(plan.scene)


def scene_text(s) -> str:
    """A scene in one line: ``box with handles, flat, on the hang small, to xylo (nexi)``."""
    return f"{s.object.replace('_', ' ')}, {s.orientation.replace('_', '-')}, on the {s.support.replace('_', ' ')}, to {s.receiver} ({s.manipulator})"


def dot_escape(text: str) -> str:
    """Text safe inside a Graphviz double-quoted string."""
    return text.replace("\\", "\\\\").replace('"', '\\"')


def derivation_text(tree, indent: str = "", seen: set | None = None) -> list[str]:
    """A derivation tree as indented lines; an atom explained once is not explained again
    (``(see above)``), which keeps the scene's own derivation from repeating."""
    seen = set() if seen is None else seen
    if tree.kind == "rule":
        where = " ".join(part for part in (tree.label, relative_location(tree.location)) if part)
        head = f"{indent}{tree.atom}   [{where}]"
    else:
        head = f"{indent}{tree.atom}   ({'fact' if tree.kind == 'fact' else tree.kind})"
    if tree.atom in seen and tree.children:
        return [f"{indent}{tree.atom}   (see above)"]
    seen.add(tree.atom)
    lines = [head] + [f"{indent}  if {condition}" for condition in tree.conditions]
    for child in tree.children:
        lines.extend(derivation_text(child, indent + "  ", seen))
    return lines


def relative_location(location: str | None) -> str | None:
    """``file:line`` with the file relative to the working directory when it lies below it."""
    if not location:
        return location
    path, _, line = location.rpartition(":")
    return f"{display_path(path)}:{line}"
