"""YAML as configs are read: PyYAML's safe loader with bounds and stricter mappings.

:class:`ConfigLoader` (a :class:`yaml.SafeLoader`, through its own hooks) adds to
PyYAML's safe loading:

* a key given twice in one mapping is an error naming the key and both lines (PyYAML
  keeps the last one silently);
* nesting deeper than :data:`MAX_DEPTH` is an error (not a ``RecursionError``);
* aliases are counted at their expanded size, so that an "alias bomb" (a few lines
  that expand to billions of values) is refused after :data:`MAX_NODES` values;
* numbers in exponent form without a dot (``1e-4``, ``5E3``) are floats, as in YAML
  1.2 (PyYAML follows YAML 1.1, which reads them as strings).

:func:`load_yaml_file` also bounds the file's size (:data:`MAX_BYTES`) and reads it as
bytes, so that PyYAML detects UTF-16 by its byte-order mark and reports a binary
file as one message.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from ..errors import ConfigError

#: the largest config file read [bytes]; configs are a few kB
MAX_BYTES = 1 << 20
#: the deepest nesting of mappings and lists
MAX_DEPTH = 50
#: the most values (scalars, mappings, lists) a document may expand to, aliases included
MAX_NODES = 100_000

_EXPONENT_FLOAT = re.compile(r"^[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+$")


class ConfigLoader(yaml.SafeLoader):
    """PyYAML's SafeLoader with duplicate keys, depth and expanded size checked."""

    def __init__(self, stream: Any):
        super().__init__(stream)
        self._depth = 0
        self._expanded = 0  # values composed so far, an alias counting as its whole node
        self._sizes: dict[int, int] = {}  # id(node) -> its expanded size

    def compose_node(self, parent: Any, index: Any) -> Any:
        alias = self.check_event(yaml.AliasEvent)
        mark = self.peek_event().start_mark
        if alias:
            node = super().compose_node(parent, index)
            size = self._sizes.get(id(node))
            if size is None:
                raise yaml.composer.ComposerError(
                    None, None, "an alias refers to the node that contains it", mark
                )
            self._count(size, mark)
            return node
        self._depth += 1
        if self._depth > MAX_DEPTH:
            raise yaml.composer.ComposerError(
                None, None, f"nested more than {MAX_DEPTH} levels deep", mark
            )
        before = self._expanded
        try:
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        self._count(1, mark)
        self._sizes[id(node)] = self._expanded - before
        return node

    def _count(self, size: int, mark: Any) -> None:
        self._expanded += size
        if self._expanded > MAX_NODES:
            raise yaml.composer.ComposerError(
                None,
                None,
                f"the document expands to more than {MAX_NODES} values (through its aliases)",
                mark,
            )

    def construct_mapping(self, node: Any, deep: bool = False) -> dict:
        if isinstance(node, yaml.MappingNode):
            seen: dict[Any, int] = {}
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue  # '<<: *base': its keys may be overridden, as YAML says
                key = self.construct_object(key_node, deep=True)
                line = key_node.start_mark.line + 1
                try:
                    first = seen.get(key)
                except TypeError:
                    continue  # unhashable: reported by PyYAML itself below
                if first is not None:
                    where = f"line {line}" if first == line else f"lines {first} and {line}"
                    raise yaml.constructor.ConstructorError(
                        None,
                        None,
                        f"duplicate key {_short(key)} ({where}); a key may appear once "
                        f"in a mapping",
                        key_node.start_mark,
                    )
                seen[key] = line
        return super().construct_mapping(node, deep)


for _first in "-+0123456789":
    ConfigLoader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT, [_first])


def _short(key: Any) -> str:
    text = repr(key)
    return text if len(text) <= 60 else text[:57] + "..."


def parse_yaml(text: str | bytes) -> Any:
    """One YAML document, read by :class:`ConfigLoader` (raises :class:`yaml.YAMLError`)."""
    loader = ConfigLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def yaml_problem(exc: yaml.YAMLError) -> str:
    """'malformed YAML at line L, column C: problem' (one line) of a PyYAML error."""
    if isinstance(exc, yaml.reader.ReaderError):
        if isinstance(exc.character, int):  # bytes that do not decode
            what = f"byte 0x{exc.character:02x} is not {exc.encoding.upper()} ({exc.reason})"
        else:
            what = f"character {exc.character!r}: {exc.reason}"
        return (
            f"not a YAML text file (UTF-8, or UTF-16 with a byte-order mark): {what}, at "
            f"position {exc.position}"
        )
    mark = getattr(exc, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    # the scanner and parser find bad syntax; the composer and constructor, bad content
    bad = (
        "invalid"
        if isinstance(exc, yaml.composer.ComposerError | yaml.constructor.ConstructorError)
        else "malformed"
    )
    return f"{bad} YAML{where}: {problem}"


def load_yaml_file(path: Path) -> Any:
    """The document of a YAML file, bounded in size, depth and expansion.

    Raises:
        ConfigError: a missing or special file, one over :data:`MAX_BYTES`, a binary
            file, malformed YAML (with its line and column), a duplicate key.
    """
    if not path.exists():
        raise ConfigError(f"config file not found ({path.resolve()})", None, path)
    if not path.is_file():
        raise ConfigError(f"not a regular file ({path.resolve()})", None, path)
    size = path.stat().st_size
    if size > MAX_BYTES:
        raise ConfigError(
            f"the file is {size / 1e6:.3g} MB; a config is at most {MAX_BYTES // 1024} kB",
            None,
            path,
        )
    try:
        return parse_yaml(path.read_bytes())
    except yaml.YAMLError as exc:
        raise ConfigError(yaml_problem(exc), None, path) from None
    except OSError as exc:
        raise ConfigError(f"cannot read the file: {exc.strerror}", None, path) from None
