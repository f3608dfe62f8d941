"""Rule files, descriptors and meshes sent with a request to ``manip serve --allow-user-rules``
(issue 18, item 3).

Before anything is grounded, the service checks what it can without parsing the files: each
name is a plain file name of its kind, and every ``#include`` names another rule file of the
same request (never a path of the server's). The files are then written to a folder of their
own, and the child process that answers the request checks, before the knowledge base is
loaded, that each mesh a descriptor names is one of the request's. ``#script`` blocks are
refused by the engine's own parser (:func:`engine.solver.parse_programs`): the service never
passes ``--allow-scripts``.
"""

from __future__ import annotations

import base64
import binascii
import re
from dataclasses import dataclass, field
from pathlib import Path

from .errors import KBError

#: A plain file name: no folder, no leading dot.
FILE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}$")
#: The file names each kind of file may have.
SUFFIXES = {"rules": (".lp",), "descriptors": (".yaml", ".yml"), "meshes": (".stl", ".obj", ".ply", ".glb")}
#: At most this many files of all kinds in one request.
MAX_FILES = 32


@dataclass(frozen=True)
class RequestFiles:
    """A request's own files: rule files and descriptors as text, meshes as bytes, by name."""

    rules: dict[str, str] = field(default_factory=dict)
    descriptors: dict[str, str] = field(default_factory=dict)
    meshes: dict[str, bytes] = field(default_factory=dict)

    @classmethod
    def from_request(cls, rules: dict[str, str] | None, descriptors: dict[str, str] | None,
                     meshes: dict[str, str] | None) -> "RequestFiles":
        """The files of a request's JSON fields, the meshes decoded from base64."""
        decoded = {}
        for name, text in (meshes or {}).items():
            try:
                decoded[name] = base64.b64decode(text, validate=True)
            except (binascii.Error, ValueError):
                raise KBError(f"meshes {name!r}: not base64 text") from None
        return cls(dict(rules or {}), dict(descriptors or {}), decoded)

    def __bool__(self) -> bool:
        return bool(self.rules or self.descriptors or self.meshes)

    def names(self) -> str:
        """The files' names, for messages."""
        return ", ".join([*self.rules, *self.descriptors, *self.meshes])

    def check(self) -> None:
        """A :class:`KBError` for a name that is not a plain file name of its kind, too many
        files, or an ``#include`` of anything but another of the request's rule files."""
        count = len(self.rules) + len(self.descriptors) + len(self.meshes)
        if count > MAX_FILES:
            raise KBError(f"the request has {count} files: at most {MAX_FILES}")
        seen: set[str] = set()
        for kind in SUFFIXES:
            for name in getattr(self, kind):
                if not FILE_NAME.match(name) or not name.endswith(SUFFIXES[kind]):
                    raise KBError(f"{kind} {name!r}: a file name without a folder, ending in "
                                  f"{' or '.join(SUFFIXES[kind])}")
                if name in seen:
                    raise KBError(f"{kind} {name!r}: the request has two files of that name")
                seen.add(name)
        for name, text in self.rules.items():
            for line, column, target in includes(text):
                if not target.startswith('"') or target[1:-1] not in self.rules:
                    raise KBError(f"{name}:{line}:{column}: #include {target} is not one of the request's rule files "
                                  f"({', '.join(self.rules)}): a request's rules may include only one another")

    def write(self, folder: Path) -> tuple[list[Path], list[Path]]:
        """The files written into ``folder``: the rule files' and the descriptors' paths."""
        for name, data in self.meshes.items():
            (folder / name).write_bytes(data)
        for files in (self.rules, self.descriptors):
            for name, text in files.items():
                (folder / name).write_text(text, encoding="utf-8")
        return [folder / name for name in self.rules], [folder / name for name in self.descriptors]


def includes(text: str) -> list[tuple[int, int, str]]:
    """Every ``#include`` directive of a rule file, outside comments and strings: its line,
    column and target as written (``"file.lp"`` or ``<name>``)."""
    found = []
    i, size = 0, len(text)
    while i < size:
        if text.startswith("%*", i):       # a block comment
            end = text.find("*%", i + 2)
            i = size if end < 0 else end + 2
        elif text[i] == "%":               # a line comment
            end = text.find("\n", i)
            i = size if end < 0 else end
        elif text[i] == '"':               # a string, with its escapes
            i += 1
            while i < size and text[i] != '"':
                i += 2 if text[i] == "\\" else 1
            i += 1
        elif text.startswith("#include", i) and not _word(text, i + len("#include")):
            start = i
            i += len("#include")
            while i < size and text[i].isspace():
                i += 1
            close = {'"': '"', "<": ">"}.get(text[i] if i < size else "")
            end = text.find(close, i + 1) if close else -1
            target = text[i:end + 1] if end >= 0 else text[i:i + 40].split("\n")[0]
            line = text.count("\n", 0, start) + 1
            found.append((line, start - (text.rfind("\n", 0, start) + 1) + 1, target))
            i = end + 1 if end >= 0 else i + 1
        else:
            i += 1
    return found


def _word(text: str, i: int) -> bool:
    return i < len(text) and (text[i].isalnum() or text[i] == "_")


def confine_meshes(descriptors: list[Path], folder: Path) -> None:
    """A :class:`KBError` if a descriptor names a mesh outside ``folder`` (the request's own
    files): called in the child, before the knowledge base is loaded."""
    from .descriptors import read_yaml

    inside = folder.resolve()
    for path in descriptors:
        document = read_yaml(path)
        for index, entry in enumerate(document if isinstance(document, list) else [document]):
            parts = entry.get("parts") if isinstance(entry, dict) else None
            for part_index, part in enumerate(parts if isinstance(parts, list) else []):
                if not isinstance(part, dict) or part.get("shape") != "mesh" or not isinstance(part.get("path"), str):
                    continue
                if (path.parent / part["path"]).resolve().parent != inside:
                    raise KBError(f"{path.name}: entry {index + 1}, field 'parts[{part_index}].path': "
                                  f"{part['path']!r} is not one of the request's meshes")
