"""Derivation trees (engine.derivation): small programs, then the shipped knowledge base."""

from __future__ import annotations

import json

import clingo
import clingo.ast
import pytest

from engine.derivation import Derivation, explain_atom, label_index, to_dict, to_dot, to_text, unsupported_rules
from conftest import KB


def solve(rules: str, facts: tuple[str, ...] = ()) -> tuple[list, set[clingo.Symbol]]:
    """Parse ``rules``, add ``facts`` as input atoms through the backend (as the engine does:
    they are in no statement) and return the statements and the atoms of the answer set."""
    statements: list = []
    clingo.ast.parse_string(rules, statements.append)
    control = clingo.Control(logger=lambda code, message: None)
    with clingo.ast.ProgramBuilder(control) as builder:
        for statement in statements:
            builder.add(statement)
    with control.backend() as backend:
        for fact in facts:
            backend.add_rule([backend.add_atom(clingo.parse_term(fact))])
    control.ground([("base", [])])
    models: list[set[clingo.Symbol]] = []
    control.solve(on_model=lambda model: models.append(set(model.symbols(atoms=True))))
    assert len(models) == 1
    return statements, models[0]


def explain(rules: str, facts: tuple[str, ...], atom: str, **options) -> Derivation:
    statements, atoms = solve(rules, facts)
    return explain_atom(clingo.parse_term(atom), statements, atoms, **options)


def leaves(d: Derivation) -> list[Derivation]:
    return [d] if not d.children else [leaf for child in d.children for leaf in leaves(child)]


def nodes(d: Derivation) -> list[Derivation]:
    return [d] + [node for child in d.children for node in nodes(child)]


# --- small programs -----------------------------------------------------------------------------


def test_a_chain_ends_in_input_facts():
    d = explain("p(X) :- q(X).\nq(X) :- r(X).", ("r(1)",), "p(1)")
    assert (str(d.atom), d.kind, d.location, d.label) == ("p(1)", "rule", "<string>:1", None)
    (q,) = d.children
    assert (str(q.atom), q.kind, q.location) == ("q(1)", "rule", "<string>:2")
    (r,) = q.children
    assert (str(r.atom), r.kind, r.location, r.children, r.conditions) == ("r(1)", "fact", None, (), ())
    assert to_text(d) == ["p(1)   [<string>:1]", "  q(1)   [<string>:2]", "    r(1)   (fact)"]


def test_a_fact_of_the_program_is_a_rule_with_an_empty_body():
    d = explain("corners(square, 4).", (), "corners(square,4)")
    assert (d.kind, d.location, d.children, d.conditions) == ("rule", "<string>:1", (), ())


def test_an_arithmetic_comparison_is_shown_instantiated():
    rules = "big(X) :- size(X, S), limit(L), S >= L."
    d = explain(rules, ("size(a,12000)", "size(b,5)", "limit(10000)"), "big(a)")
    assert d.conditions == ("12000 >= 10000",)
    assert [str(c.atom) for c in d.children] == ["size(a,12000)", "limit(10000)"]
    assert [c.kind for c in d.children] == ["fact", "fact"]
    with pytest.raises(ValueError):
        explain(rules, ("size(a,12000)", "size(b,5)", "limit(10000)"), "big(b)")


def test_a_comparison_with_arithmetic_also_shows_its_value():
    d = explain("short(O) :- len(O, L), gap(G), margin(M), L < G + M.",
                ("len(o,14000)", "gap(22000)", "margin(1000)"), "short(o)")
    assert d.conditions == ("14000 < 22000+1000 [14000 < 23000]",)


def test_negation_as_failure_is_a_condition():
    rules = "at_rest(O, S) :- config(O, S), not unstable(O, S)."
    d = explain(rules, ("config(box,floor)", "config(box,post)", "unstable(box,post)"), "at_rest(box,floor)")
    assert d.conditions == ("not unstable(box,floor)",)
    assert [str(c.atom) for c in d.children] == ["config(box,floor)"]
    with pytest.raises(ValueError):
        explain(rules, ("config(box,floor)", "config(box,post)", "unstable(box,post)"), "at_rest(box,post)")


def test_negation_with_an_anonymous_variable_means_no_such_atom():
    d = explain("lonely(O) :- object(O), not ring(O, _).", ("object(a)", "object(b)", "ring(b,r1)"), "lonely(a)")
    assert d.conditions == ("not ring(a,_)",)


def test_a_head_with_a_tuple_argument():
    d = explain("affordance(O, roll, Or, S, (rule(9), observation(figure_4_7))) :- config(O, Or, S), round(O).",
                ("config(c,flat,floor)", "round(c)"),
                "affordance(c,roll,flat,floor,(rule(9),observation(figure_4_7)))")
    assert d.kind == "rule"
    assert [str(c.atom) for c in d.children] == ["config(c,flat,floor)", "round(c)"]


def test_a_pool_in_a_body_atom_is_a_set_of_alternatives():
    d = explain("prefers(O, P) :- desc_part_role(O, P, (handle; grip; lever)).",
                ("desc_part_role(mug,p1,grip)", "desc_part_role(mug,p2,spout)"), "prefers(mug,p1)")
    assert [str(c.atom) for c in d.children] == ["desc_part_role(mug,p1,grip)"]
    with pytest.raises(ValueError):
        explain("prefers(O, P) :- desc_part_role(O, P, (handle; grip; lever)).",
                ("desc_part_role(mug,p2,spout)",), "prefers(mug,p2)")


def test_pools_and_intervals_in_heads_and_comparisons():
    rules = "step(1..8). hands(1; 2). two_handed(N) :- step(N), N = (2; 6), hands(H), H > 1."
    d = explain(rules, (), "two_handed(6)")
    assert d.conditions == ("6 = 6", "2 > 1")
    assert [(str(c.atom), c.kind) for c in d.children] == [("step(6)", "rule"), ("hands(2)", "rule")]


def test_an_assignment_binds_a_variable():
    d = explain("n(Y) :- m(X), Y = X + 1.", ("m(2)",), "n(3)")
    assert d.conditions == ("3 = 2+1",)
    assert [str(c.atom) for c in d.children] == ["m(2)"]


def test_an_equality_with_a_term_unifies():
    d = explain("obj(O) :- scene(Sc), Sc = scene(O, _).", ("scene(scene(a,b))",), "obj(a)")
    assert [str(c.atom) for c in d.children] == ["scene(scene(a,b))"]


def test_a_count_aggregate_is_evaluated_over_the_model():
    rules = "handle_count(O, N) :- object(O), N = #count { P : handle(O, P) }."
    facts = ("object(box)", "object(ball)", "handle(box,left)", "handle(box,right)")
    d = explain(rules, facts, "handle_count(box,2)")
    assert d.conditions == ("N = #count { P: handle(O,P) } [= 2]",)
    assert [str(c.atom) for c in d.children] == ["object(box)"]
    assert explain(rules, facts, "handle_count(ball,0)").conditions == ("N = #count { P: handle(O,P) } [= 0]",)


def test_min_and_max_aggregates():
    rules = """inside(In) :- range(Low, High), span(B, T), Lo = #max { B; Low }, Hi = #min { T; High },
                             In = #max { Hi - Lo; 0 }.
               first(N) :- N = #min { K, M : order(M, K) }."""
    facts = ("range(3000,43800)", "span(1000,5000)", "order(a,3)", "order(b,2)")
    d = explain(rules, facts, "inside(2000)")
    assert d.conditions == ("Lo = #max { B; Low } [= 3000]", "Hi = #min { T; High } [= 5000]",
                            "In = #max { (Hi-Lo); 0 } [= 2000]")
    assert explain(rules, facts, "first(2)").conditions == ("N = #min { K,M: order(M,K) } [= 2]",)


def test_a_sum_aggregate_and_a_guard_bound_by_the_head():
    rules = "total(S) :- S = #sum { W, P : weight(P, W) }. heavy :- 10 < #sum { W, P : weight(P, W) }."
    facts = ("weight(a,4)", "weight(b,4)", "weight(c,5)")
    assert explain(rules, facts, "total(13)").conditions == ("S = #sum { W,P: weight(P,W) } [= 13]",)
    assert explain(rules, facts, "heavy").conditions == ("10 < #sum { W,P: weight(P,W) } [= 13]",)


def test_a_choice_head():
    rules = "{ chosen(N, V) : option(N, V) } = 1 :- step(N). :- chosen(1, b)."
    d = explain(rules, ("step(1)", "option(1,a)", "option(1,b)"), "chosen(1,a)")
    assert d.conditions == ("choice 1 = { chosen(N,V): option(N,V) }",)
    assert [str(c.atom) for c in d.children] == ["step(1)", "option(1,a)"]


def test_arithmetic_in_the_head_is_checked_after_the_body():
    rules = """cavity_volume(B, (W * D / 1000) / 10 * (H / 10) / 10) :- opening(B, W, D), depth(B, H).
               object_span(O, C - D / 2, C + D / 2) :- hold_height(O, C), height(O, D)."""
    facts = ("opening(bin,24000,18000)", "depth(bin,17000)", "hold_height(o,30000)", "height(o,5000)")
    statements, atoms = solve(rules, facts)
    (volume,) = [a for a in atoms if a.name == "cavity_volume"]
    assert str(volume) == "cavity_volume(bin,7344000)"
    d = explain_atom(volume, statements, atoms)
    assert [str(c.atom) for c in d.children] == ["opening(bin,24000,18000)", "depth(bin,17000)"]
    d = explain_atom(clingo.parse_term("object_span(o,27500,32500)"), statements, atoms)
    assert [str(c.atom) for c in d.children] == ["hold_height(o,30000)", "height(o,5000)"]
    with pytest.raises(ValueError):
        explain_atom(clingo.parse_term("object_span(o,27500,32501)"), statements, atoms)


def test_integer_arithmetic_follows_clingo():
    # clingo 5: / rounds toward zero, \ has the sign of the dividend, 32-bit wrap-around.
    statements, atoms = solve("d(X / 2, X \\ 2, X * 100000) :- v(X).", ("v(-7)", "v(100000)"))
    derived = sorted(str(a) for a in atoms if a.name == "d")
    assert derived == ["d(-3,-1,-700000)", "d(50000,0,1410065408)"]
    for atom in atoms:
        if atom.name == "d":
            assert explain_atom(atom, statements, atoms).kind == "rule"


def test_cycles_terminate():
    d = explain("p(X) :- q(X). q(X) :- p(X). q(1).", (), "p(1)")
    assert [n.kind for n in nodes(d)] == ["rule", "rule"]  # p(1) <- q(1), the fact of the program
    assert str(d.children[0].atom) == "q(1)"
    # An instance whose tree would cycle is passed over for one that does not.
    d = explain("top :- x. x :- y. y :- x. x :- z.", ("z",), "top")
    assert [str(n.atom) for n in nodes(d)] == ["top", "x", "z"]


def test_a_cycle_is_cut_where_nothing_else_explains_the_atom():
    # Not an answer set of the program, but explain_atom must still stop.
    statements: list = []
    clingo.ast.parse_string("p(X) :- q(X). q(X) :- p(X).", statements.append)
    atoms = {clingo.parse_term("p(1)"), clingo.parse_term("q(1)")}
    d = explain_atom(clingo.parse_term("p(1)"), statements, atoms)
    assert [(str(n.atom), n.kind) for n in nodes(d)] == [("p(1)", "rule"), ("q(1)", "rule"), ("p(1)", "cycle")]


def test_max_depth_cuts_the_tree():
    d = explain("a(X) :- b(X). b(X) :- c(X). c(X) :- e(X).", ("e(1)",), "a(1)", max_depth=2)
    assert [(str(n.atom), n.kind) for n in nodes(d)] == [("a(1)", "rule"), ("b(1)", "rule"), ("c(1)", "depth")]


def test_an_atom_that_does_not_hold_is_refused():
    with pytest.raises(ValueError):
        explain("p(X) :- q(X).", ("q(1)",), "p(2)")
    with pytest.raises(ValueError):
        explain("p(X) :- q(X).", ("q(1)",), "unknown(1)")


def test_labels_are_looked_up_by_file_and_line(tmp_path):
    from engine.kb import read_labels

    rules = tmp_path / "rules.lp"
    # an annotation covers the rules after it up to a blank line: p's two rules, not r's
    rules.write_text("%@ rule(1): P holds when Q does.\np(X) :-\n    q(X).\np(X) :- s(X).\n\nr(X) :- p(X).\n")
    statements: list = []
    clingo.ast.parse_files([str(rules)], statements.append)
    atoms = {clingo.parse_term(a) for a in ("q(1)", "p(1)", "r(1)", "s(2)", "p(2)")}
    index = label_index(read_labels([rules]))
    d = explain_atom(clingo.parse_term("r(1)"), statements, atoms, index)
    assert (d.label, d.location) == (None, f"{rules}:6")
    assert (d.children[0].label, d.children[0].location) == ("rule(1)", f"{rules}:2")
    second = explain_atom(clingo.parse_term("p(2)"), statements, atoms, index)
    assert (second.label, second.location) == ("rule(1)", f"{rules}:4")


def test_renderings():
    d = explain("big(X) :- size(X, S), limit(L), S >= L, not small(X).", ("size(a,12000)", "limit(10000)"),
                "big(a)")
    assert to_text(d) == ["big(a)   [<string>:1]", "  if 12000 >= 10000", "  if not small(a)",
                          "  size(a,12000)   (fact)", "  limit(10000)   (fact)"]
    data = to_dict(d)
    assert json.loads(json.dumps(data)) == data
    assert data["conditions"] == ["12000 >= 10000", "not small(a)"]
    assert [child["atom"] for child in data["children"]] == ["size(a,12000)", "limit(10000)"]
    dot = to_dot(d, "why")
    assert dot.startswith("digraph why {")
    assert dot.count("->") == 2 and "shape=box" in dot and "if 12000 >= 10000" in dot


# --- the shipped knowledge base -------------------------------------------------------------------

REJECTED = ("rejected(7, release(open_fingers, onto_arms), criterion(xylo_lay_across), "
            "(largest_horizontal_dimension(14000), needs(23000)))")


@pytest.fixture(scope="module")
def reasoner(cache_dir):
    """A reasoner of this module's own (its explanations' compiled rules are not the session's),
    on the run's geometry cache."""
    from engine import Reasoner, load_kb

    return Reasoner(load_kb(cache_dir=cache_dir))


@pytest.fixture(scope="module")
def statements(reasoner):
    from engine.solver import parse_programs

    return parse_programs(reasoner.kb.rule_files)


@pytest.fixture(scope="module")
def labels(reasoner):
    from engine.kb import read_labels

    return label_index(read_labels(reasoner.kb.rule_files))


def test_a_rejected_release_reaches_the_geometry_and_the_descriptor(reasoner, statements, labels):
    answer = reasoner.solve({"object": "box_with_handles", "orientation": "flat", "support": "hang_small",
                             "receiver": "xylo"})
    atoms = set(answer.atoms)
    d = explain_atom(clingo.parse_term(REJECTED), statements, atoms, labels)
    assert d.kind == "rule"
    path, line = d.location.rsplit(":", 1)
    assert path.replace("\\", "/").endswith("kb/constraints/strategy.lp") and int(line) > 0
    facts = {str(leaf.atom) for leaf in leaves(d) if leaf.kind == "fact"}
    assert "geom_body_largest_horizontal_dimension(box_with_handles,flat,14000)" in facts
    assert "desc_receiving(xylo,arm_gap,22000)" in facts
    assert all(leaf.kind in ("fact", "rule") for leaf in leaves(d))  # no cycle, no depth cut-off
    between = next(c for c in d.children if c.atom.name == "falls_between_arms")
    assert between.label == "criterion(xylo_arm_gap)"
    assert between.conditions == ("14000 < 22000+1000 [14000 < 23000]",)
    text = "\n".join(to_text(d))
    assert "kb/constraints/strategy.lp:" in text and "(fact)" in text


def test_unstable_is_rule_28(reasoner, statements, labels):
    atoms = set(reasoner.solve({"object": "box_with_handles"}).atoms)
    d = explain_atom(clingo.parse_term("unstable(box_with_handles,upright,floor)"), statements, atoms, labels)
    assert d.kind == "rule" and d.label == "rule(28)"
    line = next(n for n, text in enumerate((KB / "rules.lp").read_text().splitlines(), 1) if text.startswith("unstable(O, Or, S) :-"))
    assert d.location.replace("\\", "/").endswith(f"kb/rules.lp:{line}")
    assert {str(c.atom) for c in d.children} >= {"param(stability_tolerance,10)"}
    assert any(c.atom.name == "geom_stability_margin" and c.kind == "fact" for c in d.children)


def test_every_rule_of_the_knowledge_base_can_be_read(statements):
    assert unsupported_rules(statements) == []


def test_a_second_explanation_compiles_no_rule_again(reasoner, statements, labels, monkeypatch):
    """Explaining compiles each rule it needs once per program: asked again, it compiles none and
    gives the same derivation. (How long it takes is bench/bench_explain.py's, docs/performance.md:
    no timed assertion here.)"""
    from engine import derivation

    atoms = set(reasoner.solve({"object": "box_with_handles", "orientation": "flat", "support": "hang_small",
                                "receiver": "xylo"}).atoms)
    atom = clingo.parse_term(REJECTED)
    first = explain_atom(atom, statements, atoms, labels)  # compiles the rules it needs
    compiled, compile_rule = [], derivation._compile_rule
    monkeypatch.setattr(derivation, "_compile_rule", lambda statement: compiled.append(statement) or compile_rule(statement))
    again = explain_atom(atom, statements, atoms, labels)
    assert compiled == [] and again == first and first.children
    derivation._PROGRAMS.clear()   # a new program compiles them anew: the counter sees it
    assert explain_atom(atom, statements, atoms, labels) == first and compiled


def test_ctrl_c_waits_until_clingo_has_returned():
    """A KeyboardInterrupt raised inside one of clingo's callbacks aborts the process, so
    Ctrl-C is held back while clingo runs and raised as soon as it returns."""
    import os
    import signal

    from engine.interrupts import interrupts_held

    reached = []
    with pytest.raises(KeyboardInterrupt):
        with interrupts_held():
            os.kill(os.getpid(), signal.SIGINT)
            reached.append("after the signal")
    assert reached == ["after the signal"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
