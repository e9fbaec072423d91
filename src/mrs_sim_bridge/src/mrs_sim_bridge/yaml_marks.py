"""YAML documents with the position of every key and value, for errors that point at them.

`load(path)` returns the document (as `yaml.safe_load` would) and a `Marks` object that
maps a key path such as `("objects", 2, "appear_at")` to the 1-based (line, column) of that
value in the file. A key given twice in one mapping is an error (PyYAML would silently keep
the last one). The file is read with `mrs_synthesis.files.load_yaml`: bounded nesting, no
alias bombs, bad tags and values reported at their position.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import yaml

from mrs_synthesis.files import TextFileError as YamlFileError
from mrs_synthesis.files import load_yaml

__all__ = ["YamlFileError", "Marks", "key_text", "load"]


def key_text(keypath: Sequence[Any]) -> str:
    """`objects[2].appear_at` for ("objects", 2, "appear_at")."""
    out = ""
    for part in keypath:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


class Marks:
    """Positions of the values of one document, by key path."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.values: dict[tuple[Any, ...], tuple[int, int]] = {}
        self.keys: dict[tuple[Any, ...], tuple[int, int]] = {}

    def at(self, keypath: Sequence[Any]) -> tuple[int, int] | None:
        """(line, col) of the value at `keypath`, else of its nearest ancestor, else None."""
        keypath = tuple(keypath)
        while keypath not in self.values and keypath:
            keypath = keypath[:-1]
        return self.values.get(keypath)

    def error(self, keypath: Sequence[Any], problem: str, at_key: bool = False) -> YamlFileError:
        """A `YamlFileError` at the value of `keypath` (at its key with `at_key`)."""
        pos = (self.keys.get(tuple(keypath)) if at_key else None) or self.at(keypath) or (None, None)
        return YamlFileError(self.path, problem, key_text(keypath) or None, *pos)

    def record(self, node: yaml.Node, keypath: tuple[Any, ...] = ()) -> None:
        self.values[keypath] = (node.start_mark.line + 1, node.start_mark.column + 1)
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, value_node in node.value:
                key = key_node.value if isinstance(key_node, yaml.ScalarNode) else None
                if key in seen:
                    line, col = key_node.start_mark.line + 1, key_node.start_mark.column + 1
                    raise YamlFileError(self.path, "key given twice", key_text(keypath + (key,)),
                                        line, col)
                seen.add(key)
                self.keys[keypath + (key,)] = (key_node.start_mark.line + 1,
                                               key_node.start_mark.column + 1)
                self.record(value_node, keypath + (key,))
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                self.record(item, keypath + (i,))


def load(path: str | os.PathLike[str]) -> tuple[Any, Marks]:
    """(document, Marks) of the YAML file at `path`; a missing file or bad YAML is a
    `YamlFileError` naming the file (and the line where the syntax breaks)."""
    path = str(path)
    doc, node = load_yaml(path)
    marks = Marks(path)
    if node is not None:
        marks.record(node)
    return doc, marks
