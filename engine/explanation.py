"""Explanations a person reads in seconds: the cause first, the scaffolding folded, units shown.

:class:`SceneExplainer` solves a scene once and answers why an atom holds (a derivation) or
does not (an absence: engine/derivation.py). Two views of a plan's rejections
(engine/strategies.py) and their trees are built on it:

* :func:`summary` — for an impossible scene, the step with no option and, for each of its
  values, one line (value, label, the triggering values in units, the rule's file:line); then
  the other steps' rejections, a line each (the same label and values for several grasp
  targets of one maneuver make one line);
* :func:`fold` — a derivation tree without the atoms that only restate the scene or the
  vocabulary (``kb/explain/presentation.yaml`` declares which), each input fact with its
  units and where it comes from, the labelled rules in between.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field, replace

from .derivation import (Absence, Derivation, Explainer, absence_lines, absence_record, explain_absence, index_model,
                         label_index, matching_atoms)
from .answers import HandOver
from .kb import KnowledgeBase
from .presentation import Fold, label_title
from .render import dot_escape, relative_location


class SceneExplainer:
    """Why atoms hold, or do not, in one scene's answer set (or the whole world's)::

        explainer = SceneExplainer(reasoner, plan.scene.scope())
        explainer.rejection(rejection)      # the derivation of a rejection
        explainer.why_not("affords(cylinder, loop_over(xylo), flat, table)")
    """

    #: How deep a derivation goes, and a why-not below the rule it starts from.
    DERIVATION_DEPTH = 8
    ABSENCE_DEPTH = 4

    def __init__(self, reasoner, scope: dict | None = None):
        self.reasoner = reasoner
        self.answer = reasoner.solve(scope or {})
        self.model = index_model(self.answer.atoms)  # indexed once for every question below
        self._rejections: dict | None = None
        self.labels = label_index(reasoner.kb.labels)
        self.quantities = reasoner.kb.presentation.argument_quantities
        self._absences: dict[str, Absence] = {}
        self._derivations: Explainer | None = None   # made on the first question, kept for the next

    def rejection(self, rejection) -> Derivation:
        """The derivation tree of a rejection: the rules and facts that made it hold."""
        from .answers import rejection_atoms

        if self._rejections is None:
            self._rejections = rejection_atoms(self.answer)
        atom = self._rejections[(rejection.step, str(rejection.value), rejection.reason.label)]
        return self.why(atom)

    def why(self, atom) -> Derivation:
        """The derivation of an atom that holds (a ground atom, clingo's symbol or its text)."""
        import clingo

        symbol = atom if isinstance(atom, clingo.Symbol) else clingo.parse_term(str(atom))
        if self._derivations is None:
            self._derivations = Explainer(self.reasoner.statements, self.model, self.labels, self.DERIVATION_DEPTH,
                                          self.quantities)
        return self._derivations.why(symbol)

    def why_not(self, atom: str) -> Absence:
        """Why no atom matching ``atom`` (variables and ``_`` allowed) holds."""
        if atom not in self._absences:
            self._absences[atom] = explain_absence(atom, self.reasoner.statements, self.model, self.labels,
                                                   self.ABSENCE_DEPTH, self.quantities)
        return self._absences[atom]

    def matching(self, atom: str) -> list:
        """The atoms of the answer set that match an atom pattern."""
        return matching_atoms(atom, self.model)


@dataclass(frozen=True)
class RejectionLine:
    """One line of a summary: a step's value, what rejects it and why."""

    step: int
    value: str  # the thesis's wording of the value
    terms: tuple[str, ...]  # the value's terms this line stands for (several grasp targets)
    targets: tuple[str, ...]  # what tells those terms apart, in words (their grasp targets)
    label: str
    title: str  # the label in a few words: "Constraint 2, may not rotate the object about an axis on its body"
    text: str | None  # the rule's annotation
    location: str | None  # its file:line
    detail: str  # the triggering values, in units

    def line(self, titled: bool = True) -> str:
        """``value (targets): label[, title] (file:line): triggering values``."""
        where = f" ({self.location})" if self.location else ""
        targets = f" ({', '.join(self.targets)})" if len(self.terms) > 1 else ""
        label = self.title if titled else label_title(self.label)
        return f"{self.value}{targets}: {label}{where}: {self.detail}"

    def record(self) -> dict:
        return {"step": self.step, "value": self.value, "terms": list(self.terms), "label": self.label,
                "title": self.title, "text": self.text, "location": self.location, "detail": self.detail}


@dataclass(frozen=True)
class Summary:
    """The cause first: the steps with no option, their values' rejections, then the rest."""

    scene: str
    feasible: int
    impossible_steps: tuple[int, ...]
    step_names: dict[int, str]
    decisive: tuple[RejectionLine, ...]  # the values of the first step with no option
    others: tuple[RejectionLine, ...]  # every other rejection

    def lines(self) -> list[str]:
        if self.impossible_steps:
            step = self.impossible_steps[0]
            lines = [f"{self.scene}: impossible: step {step} ({self.step_names.get(step, '')}) has no option left"]
            lines.extend(f"  {rejection.line()}" for rejection in self.decisive)
        else:
            lines = [f"{self.scene}: {self.feasible} feasible strategies"]
        if self.others:
            lines.append("rejected at other steps:" if self.impossible_steps else "rejected:")
            lines.extend(f"  step {r.step}: {r.line(titled=False)}" for r in self.others)
        return lines

    def record(self) -> dict:
        return {"feasible": self.feasible, "impossible_steps": list(self.impossible_steps),
                "no_option": [r.record() for r in self.decisive], "other_rejections": [r.record() for r in self.others]}


def summary(kb: KnowledgeBase, plan, rejections: list, scene_words: str, step_names: dict[int, str]) -> Summary:
    """The summary of a plan's ``rejections`` (all of them, or those a query kept)."""
    first = plan.impossible_steps[0] if plan.impossible_steps else None
    lines = _grouped(kb, rejections)
    return Summary(scene_words, len(plan.strategies), tuple(plan.impossible_steps), step_names,
                   tuple(line for line in lines if line.step == first),
                   tuple(line for line in lines if line.step != first))


def _grouped(kb: KnowledgeBase, rejections: list) -> list[RejectionLine]:
    presentation = kb.presentation
    groups: dict[tuple, list] = {}
    for r in rejections:
        key = (r.step, r.text or str(r.value), r.reason.label, presentation.detail_words(r.reason.detail))
        groups.setdefault(key, []).append(r)
    # one value rejected by one label for several reasons (an approach blocked by two boxes)
    # makes one line whose details are joined
    merged: dict[tuple, tuple[list, list[str]]] = {}
    for (step, value, label, detail), members in groups.items():
        key = (step, value, label, tuple(str(r.value) for r in members))
        merged.setdefault(key, (members, []))[1].append(detail)
    lines = []
    for (step, value, label, terms), (members, details) in merged.items():
        annotation = kb.label(label)
        lines.append(RejectionLine(step, value, terms, tuple(_target_words(r.value) for r in members), label,
                                   presentation.title(label), annotation.text if annotation else None,
                                   annotation.location() if annotation else None, "; ".join(details)))
    return sorted(lines, key=lambda line: line.step)


# --- folded trees ------------------------------------------------------------------------------


@dataclass(frozen=True)
class FoldedNode:
    """A derivation node as a person reads it."""

    atom: str  # with its numbers in units
    kind: str  # "fact", "rule", "cycle", "depth"
    label: str | None
    location: str | None
    source: str | None  # an input fact's descriptor file and field, or what geometry computed it from
    conditions: tuple[str, ...]
    children: tuple["FoldedNode", ...]
    key: str  # the atom as clingo writes it: a node's identity
    why_not: tuple[Absence | None, ...] = ()  # per condition: why its negated atom is missing


@dataclass
class FoldedTree:
    """A folded derivation and what was folded out of it."""

    root: FoldedNode
    folded: Counter = field(default_factory=Counter)  # atoms folded, by Fold


def fold(tree: Derivation, kb: KnowledgeBase, why_not=None) -> FoldedTree:
    """The tree without its scaffolding (each scaffolding atom's subtree is folded with it);
    with ``why_not`` (e.g. :meth:`SceneExplainer.why_not`), each negated condition is explained
    by why its atom is missing, scaffolding folded there too."""
    presentation = kb.presentation
    folded: Counter = Counter()

    def absence(text: str | None) -> Absence | None:
        if text is None or why_not is None or presentation.fold_of_text(text):
            return None
        return fold_absence(why_not(text), kb)

    def count(node: Derivation, group: Fold) -> None:
        folded[group] += 1
        for child in node.children:
            count(child, group)

    def visit(node: Derivation) -> FoldedNode:
        children = []
        for child in node.children:
            group = presentation.fold_of(child.atom)
            if group is not None:
                count(child, group)
            else:
                children.append(visit(child))
        source = presentation.source(node.atom, kb) if node.kind == "fact" else None
        return FoldedNode(presentation.term_text(node.atom, node.quantities or None), node.kind, node.label,
                          relative_location(node.location), source, node.conditions, tuple(children), str(node.atom),
                          tuple(absence(text) for text in node.absent))

    root = visit(tree)
    return FoldedTree(root, Counter({group: folded[group] for group in presentation.folds if group in folded}))


def fold_absence(absence: Absence, kb: KnowledgeBase) -> Absence:
    """A why-not without the scaffolding atoms among what its rules' bodies satisfied."""
    presentation = kb.presentation
    attempts = []
    for attempt in absence.attempts:
        kept = [(text, atom) for text, atom in zip(attempt.held, attempt.held_atoms)
                if atom is None or presentation.fold_of(atom) is None]
        attempts.append(replace(attempt, held=tuple(t for t, _ in kept), held_atoms=tuple(a for _, a in kept),
                                location=relative_location(attempt.location),
                                missing=fold_absence(attempt.missing, kb) if attempt.missing else None))
    return replace(absence, attempts=tuple(attempts), given=tuple(_given_text(text, kb) for text in absence.given))


def _given_text(text: str, kb: KnowledgeBase) -> str:
    """A given fact with its units and where it comes from."""
    import clingo

    symbol = clingo.parse_term(text)
    source = kb.presentation.source(symbol, kb)
    return kb.presentation.term_text(symbol) + (f" ({source})" if source else "")


def folded_lines(tree: FoldedTree, scene: str, indent: str = "", seen: set | None = None) -> list[str]:
    """The folded tree as indented lines: the folded groups in one line each, then the tree; an
    atom explained once is shown again only as ``(see above)``."""
    seen = set() if seen is None else seen
    lines = [f"{indent}({group.says.format(scene=scene)}: {n} atom{'s' if n != 1 else ''} folded)"
             for group, n in tree.folded.items()]
    lines.extend(_node_lines(tree.root, indent, seen))
    return lines


def _node_lines(node: FoldedNode, indent: str, seen: set) -> list[str]:
    if node.key in seen and node.children:
        return [f"{indent}{node.atom}   (see above)"]
    seen.add(node.key)
    if node.kind == "rule":
        where = " ".join(part for part in (node.label, node.location) if part)
        head = f"{indent}{node.atom}   [{where}]"
    elif node.kind == "fact":
        head = f"{indent}{node.atom}   ({node.source or 'fact'})"
    else:
        head = f"{indent}{node.atom}   ({node.kind})"
    lines = [head]
    for index, condition in enumerate(node.conditions):
        lines.append(f"{indent}  if {condition}")
        absence = node.why_not[index] if index < len(node.why_not) else None
        if absence is not None:
            lines.extend(absence_lines(absence, indent + "      ", seen))
    for child in node.children:
        lines.extend(_node_lines(child, indent + "  ", seen))
    return lines


def folded_record(tree: FoldedTree, scene: str) -> dict:
    """The folded tree as JSON-ready data."""
    def node(n: FoldedNode) -> dict:
        return {"atom": n.key, "text": n.atom, "kind": n.kind, "label": n.label, "location": n.location,
                "source": n.source, "conditions": list(n.conditions),
                "why_not": [absence_record(a) if a else None for a in n.why_not] or [None] * len(n.conditions),
                "children": [node(c) for c in n.children]}

    return {"folded": [{"group": g.name, "says": g.says.format(scene=scene), "atoms": n} for g, n in tree.folded.items()],
            "tree": node(tree.root)}


def folded_dot(trees: list[FoldedTree], scene: str, titles: list[str] | None = None,
               graph_name: str = "explanation") -> str:
    """Folded trees as one Graphviz digraph: a node per atom (shared between trees), each edge
    once; a title node above each tree (e.g. the rejection it explains), and each why-not as a
    dashed edge to the rule attempts that fail."""
    ids: dict[str, str] = {}
    lines = [f"digraph {graph_name} {{", "  rankdir=LR;", '  node [shape=box, fontname="Helvetica"];']
    edges: set[tuple[str, str]] = set()
    folded: Counter = Counter()

    def node_line(ident: str, texts: list[str], shape: str, extra: str = "") -> None:
        label = "\\n".join(dot_escape(text) for text in texts)
        lines.append(f'  {ident} [label="{label}", shape={shape}{extra}];')

    def edge(a: str, b: str, attributes: str = "") -> None:
        if (a, b) not in edges:
            edges.add((a, b))
            lines.append(f"  {a} -> {b}{attributes};")

    def visit_absence(absence: Absence) -> str:
        key = "absent:" + absence.atom
        if key in ids:
            return ids[key]
        ident = ids[key] = f"n{len(ids)}"
        texts = [f"{absence.atom} does not hold"]
        if absence.given:
            texts.append("given: " + ", ".join(absence.given))
        node_line(ident, texts, "box", ", style=dashed")
        for index, attempt in enumerate(absence.attempts):
            attempt_id = f"{ident}_{index}"
            where = " ".join(p for p in (attempt.label, attempt.location) if p)
            node_line(attempt_id, [f"[{where}]", f"fails at: {attempt.failed}"], "note", ", style=dashed")
            edge(ident, attempt_id)
            if attempt.missing is not None:
                edge(attempt_id, visit_absence(attempt.missing))
        return ident

    def visit(node: FoldedNode) -> str:
        if node.key in ids:
            return ids[node.key]
        ident = ids[node.key] = f"n{len(ids)}"
        texts = [node.atom] + [f"if {c}" for c in node.conditions]
        texts.append(" ".join(p for p in (node.label, node.location) if p) if node.kind == "rule" else (node.source or node.kind))
        node_line(ident, texts, "note" if node.kind == "rule" and node.label else "box")
        for child in node.children:
            edge(ident, visit(child))
        for absence in node.why_not:
            if absence is not None:
                edge(ident, visit_absence(absence), ' [style=dashed, label="why not"]')
        return ident

    for index, tree in enumerate(trees):
        root = visit(tree.root)
        if titles:
            node_line(f"title{index}", [titles[index]], "ellipse", ", color=red")
            edge(f"title{index}", root)
        folded.update(tree.folded)
    if folded:
        node_line("folded", [f"{g.says.format(scene=scene)}: {n} atoms folded" for g, n in folded.items()], "plaintext")
    lines.append("}")
    return "\n".join(lines)


def _target_words(value) -> str:
    """A step value's grasp target in words (``part(handle_left)``: handle left), a hand-over's
    by the receiver's grasp, else the value."""
    if isinstance(getattr(value, "mode", None), HandOver):
        return _target_words(value.mode.grasp)
    target = getattr(value, "target", None)
    if target is None:
        return str(value)
    text = str(target)
    if text.startswith("part("):
        text = text.removeprefix("part(").removesuffix(")")
    return text.replace("_", " ")
