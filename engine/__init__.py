"""manip's engine: a knowledge base of descriptors, geometry and rules, solved with clingo.

The pipeline runs one way: descriptors (:mod:`engine.descriptors`) -> geometry facts
(:mod:`engine.geometry`, cached by :mod:`engine.geometry_cache`) -> ASP facts
(:mod:`engine.facts`) -> clingo (:mod:`engine.solver`, :mod:`engine.reasoner`) -> typed
answers (:mod:`engine.answers`) -> catalogue, repertoire, affordances and queries.

The small Python API that the CLI itself uses::

    from engine import load_kb, Reasoner, derive_catalogue
    kb = load_kb()                          # the shipped kb/, validated, geometry cached
    facts = kb.facts()                      # the desc_/geom_/obs_/param facts, as typed Fact objects
    reasoner = Reasoner(kb)
    answer = reasoner.solve({"object": "cylinder"})
    answer.rows("affords", 2)               # [("cylinder", "roll_when_tapped"), ...]
    find(parse_pattern("affords(O,A)"), answer.atoms)   # what `manip query` does
    derive_catalogue(reasoner, "experiment").scenes
    from engine.strategies import plan, resolve_scene
    plan(reasoner, resolve_scene(reasoner, "cylinder", "upright", "floor", "bin")).strategies
"""

from . import numerics  # noqa: F401  (first: numpy's loops held at AVX2 before numpy is imported)
from .catalogue import derive_catalogue, draw
from .errors import KBError
from .kb import KnowledgeBase, load_kb
from .pattern import find, parse_pattern
from .reasoner import Reasoner

__all__ = ["KBError", "KnowledgeBase", "Reasoner", "derive_catalogue", "draw", "find", "load_kb", "parse_pattern"]
