"""Parameter files: TOML tables whose every quantity carries its unit and source.

A quantity is written ``name = { value = 22, unit = "kN/m", source = "paper Table 1, k_sr" }``,
optionally with ``uncertain = true`` and a ``note``; ``value`` may be a number or a list of numbers.
The loader converts to SI and checks the dimension the model asks for, so a value without its
unit, a unit of the wrong kind, a missing field or a negative mass is refused with an
:class:`~models.runtime.errors.InputError` naming the file and the dotted field.

**Strict files.** Every file is checked on load for the form of its quantities (only the keys
``value``, ``unit``, ``source``, ``uncertain``, ``note``; a number or a list of numbers as value,
never a string or a boolean; a known unit). A loader that passes a *schema* (``Params.load(path,
schema)`` or ``params.check(schema)``) also has every key of the file checked: an unknown or
misspelt key is refused (with "did you mean" for a near miss), and so is a value of the wrong
type or shape, before anything is computed. The schemas are data, one per kind of file, in
:mod:`models.config.schemas`; **to add a key** to a file, add it to that file's schema there (the
grammar is in :func:`check_table`).
"""

from __future__ import annotations

import difflib
import hashlib
import os
import tomllib
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from models.config.units import UNITS
from models.runtime.errors import InputError
from models.runtime.paths import PROJECT_ROOT

PACKAGE_DATA = PROJECT_ROOT / "models"  # the parameter files


class Params:
    """A view on one table of a parameter file; fields are addressed by dotted names."""

    def __init__(self, data: dict[str, Any], file: Path, prefix: str = ""):
        self._data = data
        self.file = file
        self.prefix = prefix

    @classmethod
    def load(cls, path: str | Path, schema: Any = None) -> "Params":
        """Read a parameter file; its quantities' form is checked, and with ``schema`` (see
        :func:`check_table`) every key of it."""
        path = Path(path)
        try:
            text = path.read_bytes()
        except OSError:
            raise InputError(path, None, "an existing, readable parameter file") from None
        try:
            data = tomllib.loads(text.decode("utf-8"))
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise InputError(path, None, "valid TOML", str(exc)) from None
        check_quantities(data, path)
        params = cls(data, path)
        if schema is not None:
            params.check(schema)
        return params

    def check(self, schema: Any) -> "Params":
        """Refuse a key of this table that ``schema`` does not know, or a value of the wrong
        type or shape (:class:`InputError` naming the file and the dotted field)."""
        check_table(self._data, schema, self.file, self.prefix)
        return self

    # -- navigation -------------------------------------------------------------------------
    def _name(self, field: str) -> str:
        return f"{self.prefix}.{field}" if self.prefix else field

    def _lookup(self, field: str) -> Any:
        node: Any = self._data
        for part in field.split("."):
            if not isinstance(node, dict) or part not in node:
                raise InputError(self.file, self._name(field), "this field (missing)")
            node = node[part]
        return node

    def has(self, field: str) -> bool:
        try:
            self._lookup(field)
        except InputError:
            return False
        return True

    def section(self, field: str) -> "Params":
        node = self._lookup(field)
        if not isinstance(node, dict):
            raise InputError(self.file, self._name(field), "a table")
        return Params(node, self.file, self._name(field))

    def keys(self) -> list[str]:
        return list(self._data.keys())

    def sections(self) -> Iterator[tuple[str, "Params"]]:
        """The sub-tables of this table that are not quantities, in file order."""
        for key, node in self._data.items():
            if isinstance(node, dict) and "value" not in node:
                yield key, Params(node, self.file, self._name(key))

    # -- values -----------------------------------------------------------------------------
    def quantity(
        self, field: str, si_unit: str, *, positive: bool = False, nonnegative: bool = False
    ) -> Any:
        """The field's value in SI (float, or ndarray for a list), checked against ``si_unit``."""
        name = self._name(field)
        node = self._lookup(field)
        if not isinstance(node, dict) or "value" not in node:
            raise InputError(
                self.file, name, f'a table {{ value = ..., unit = "{si_unit}" }}', node
            )
        if "unit" not in node:
            raise InputError(
                self.file, name, f"a unit convertible to {si_unit}", "a value without its unit"
            )
        unit = node["unit"]
        if unit not in UNITS or UNITS[unit][1] != si_unit:
            raise InputError(self.file, name, f"a unit convertible to {si_unit}", unit)
        raw = node["value"]
        if not _is_numeric(raw):
            raise InputError(self.file, f"{name}.value", "a number or a list of numbers", raw)
        try:
            arr = np.asarray(raw, dtype=float)
        except (TypeError, ValueError):
            raise InputError(self.file, name, "a number or a list of numbers", raw) from None
        if not np.all(np.isfinite(arr)):
            raise InputError(self.file, name, "finite numbers", raw)
        if positive and not np.all(arr > 0):
            raise InputError(self.file, name, "a positive value", raw)
        if nonnegative and not np.all(arr >= 0):
            raise InputError(self.file, name, "a non-negative value", raw)
        value = arr * UNITS[unit][0]
        return float(value) if value.ndim == 0 else value

    def number(self, field: str, **kw: bool) -> float:
        """A dimensionless quantity (unit "1")."""
        return self.quantity(field, "1", **kw)

    def text(self, field: str, choices: tuple[str, ...] | None = None) -> str:
        node = self._lookup(field)
        if not isinstance(node, str) or (choices is not None and node not in choices):
            expected = f"one of {', '.join(choices)}" if choices else "a string"
            if isinstance(node, str) and choices:
                expected += did_you_mean(node, choices)
            raise InputError(self.file, self._name(field), expected, node)
        return node

    def source(self, field: str) -> str:
        node = self._lookup(field)
        return node.get("source", "") if isinstance(node, dict) else ""


# -- strictness: the form of quantities, and schemas ----------------------------------------------
QUANTITY_KEYS = ("value", "unit", "source", "uncertain", "note")
DOC_KEYS = ("description", "note")  # allowed, as strings, in every table of every schema


def did_you_mean(word: str, candidates: Any) -> str:
    """`` (did you mean 'x'?)`` for the nearest of ``candidates``, or ``""``."""
    near = difflib.get_close_matches(str(word), [str(c) for c in candidates], n=1, cutoff=0.6)
    return f" (did you mean {near[0]!r}?)" if near else ""


def _is_numeric(raw: Any) -> bool:
    """A TOML number (int or float, never a bool or string) or a (nested) list of them."""
    if isinstance(raw, bool):
        return False
    if isinstance(raw, (int, float)):
        return True
    return isinstance(raw, list) and len(raw) > 0 and all(_is_numeric(r) for r in raw)


def _dotted(prefix: str, key: str) -> str:
    return f"{prefix}.{key}" if prefix else key


def check_quantities(data: Any, file: Path, prefix: str = "") -> None:
    """Every quantity table (a table with a ``value`` or a ``unit``) of a file has only the keys
    of :data:`QUANTITY_KEYS`, a numeric value, a known unit and a boolean ``uncertain``."""
    if isinstance(data, list):
        for i, item in enumerate(data):
            if isinstance(item, dict):
                check_quantities(item, file, f"{prefix}[{i}]")
        return
    if not isinstance(data, dict):
        return
    if "value" not in data and "unit" not in data:
        for key, node in data.items():
            check_quantities(node, file, _dotted(prefix, key))
        return
    for key in data:
        if key not in QUANTITY_KEYS:
            raise InputError(
                file,
                _dotted(prefix, key),
                "a key of a quantity ("
                + ", ".join(QUANTITY_KEYS)
                + ")"
                + did_you_mean(key, QUANTITY_KEYS),
                "an unknown key",
            )
    if "value" not in data:
        raise InputError(file, _dotted(prefix, "value"), "this field (missing)")
    if not _is_numeric(data["value"]):
        raise InputError(
            file,
            _dotted(prefix, "value"),
            "a number or a list of numbers (without quotes)",
            data["value"],
        )
    unit = data.get("unit")
    if unit is not None and (not isinstance(unit, str) or unit not in UNITS):
        raise InputError(
            file, _dotted(prefix, "unit"), "a known unit" + did_you_mean(unit, UNITS), unit
        )
    for key, kind, name in (
        ("uncertain", bool, "true or false"),
        ("source", str, "a string"),
        ("note", str, "a string"),
    ):
        if key in data and not isinstance(data[key], kind):
            raise InputError(file, _dotted(prefix, key), name, data[key])


class OneOf:
    """A table whose keys depend on one of its string fields (``tag``): ``variants[tag value]``
    (a schema table), plus ``common`` keys. A tag value without a variant (a kind another
    module registers later) is checked by the generic quantity checks only."""

    def __init__(self, tag: str, variants: dict[str, dict], common: dict | None = None):
        self.tag, self.variants, self.common = tag, variants, dict(common or {})


def _shape_ok(raw: Any, shape: str) -> bool:
    if not _is_numeric(raw):
        return False
    try:
        arr = np.asarray(raw, dtype=float)
    except ValueError:  # a ragged list of lists
        return False
    if shape == "*":
        return True
    dims = shape.split(",") if shape else []
    if arr.ndim != len(dims):
        return False
    return all(d == "n" or int(d) == n for d, n in zip(dims, arr.shape))


def _shape_words(shape: str) -> str:
    if not shape:
        return "a single number (not a list)"
    if shape == "*":
        return "a number or a list of numbers"
    if shape == "n":
        return "a list of numbers"
    if "," not in shape:
        return f"a list of {shape} numbers"
    return f"a table of numbers of shape ({shape.replace('n', 'any')})"


def check_value(node: Any, spec: Any, file: Path, name: str) -> None:
    """``node`` against one schema entry (grammar in :func:`check_table`)."""
    if isinstance(spec, (dict, OneOf)):
        if not isinstance(node, dict) or "value" in node:
            raise InputError(file, name, "a table", node)
        check_table(node, spec, file, name)
        return
    kind, _, arg = spec.partition(":")
    if kind == "open":
        return
    if kind == "Q":
        si, _, shape = arg.partition(":")
        if not isinstance(node, dict) or "value" not in node:
            raise InputError(
                file, name, f'a table {{ value = ..., unit = "{si}", source = ... }}', node
            )
        if "unit" not in node:
            raise InputError(file, name, f"a unit convertible to {si}", "a value without its unit")
        if UNITS[node["unit"]][1] != si:
            raise InputError(
                file, _dotted(name, "unit"), f"a unit convertible to {si}", node["unit"]
            )
        if not _shape_ok(node["value"], shape):
            raise InputError(file, _dotted(name, "value"), _shape_words(shape), node["value"])
    elif kind == "str":
        choices = arg.split("|") if arg else None
        if not isinstance(node, str) or (choices and node not in choices):
            expected = f"one of {', '.join(choices)}" if choices else "a string"
            if isinstance(node, str) and choices:
                expected += did_you_mean(node, choices)
            raise InputError(file, name, expected, node)
    elif kind == "str[]":
        if not isinstance(node, list) or not all(isinstance(x, str) for x in node):
            raise InputError(file, name, "a list of strings", node)
    elif kind == "bool":
        if not isinstance(node, bool):
            raise InputError(file, name, "true or false", node)
    elif kind == "int":
        if isinstance(node, bool) or not isinstance(node, int):
            raise InputError(file, name, "a whole number", node)
    elif kind == "scalar":  # a command-line option value in a run file
        if isinstance(node, (dict, list)):
            raise InputError(file, name, "a string, number or boolean", node)
    else:  # a defect of the schema itself
        raise ValueError(f"unknown schema entry {spec!r} for {name}")


def check_table(data: dict, schema: Any, file: Path, prefix: str = "") -> None:
    """Check a table against its schema; an unknown key, a wrong type or shape is refused.

    Grammar (data, so that a new key is one line in :mod:`models.config.schemas`):

    - a ``dict`` maps each allowed key to its entry; the key ``"*"`` gives the entry of any
      other key (tables of user-chosen names, e.g. ``[events.<name>]``); the keys of
      :data:`DOC_KEYS` are allowed everywhere as strings;
    - ``OneOf(tag, variants, common)``: keys chosen by a string field (e.g. a profile's kind);
    - ``"Q:<SI unit>"`` a quantity of that dimension holding one number; ``"Q:<SI>:3"`` a list
      of 3, ``"Q:<SI>:n"`` a list of any length, ``"Q:<SI>:n,2"`` a table of rows of 2,
      ``"Q:<SI>:*"`` any of these;
    - ``"str"``, ``"str:a|b"`` (one of), ``"str[]"`` (list of strings), ``"bool"``, ``"int"``;
    - ``"open"``: anything (a part of the file owned by a loader that checks it itself; its
      quantities still get :func:`check_quantities`).
    """
    if isinstance(schema, OneOf):
        tag = data.get(schema.tag)
        variant = schema.variants.get(tag) if isinstance(tag, str) else None
        if variant is None:
            if isinstance(tag, str) or schema.tag not in data:
                # unknown (or missing) tag: the loader names it; other keys: generic checks only
                fields = {**schema.common, schema.tag: "str", "*": "open"}
            else:
                fields = {**schema.common, schema.tag: "str"}
        else:
            fields = {**schema.common, schema.tag: "str", **variant}
        check_table(data, fields, file, prefix)
        return
    if not isinstance(data, dict):
        raise InputError(file, prefix or None, "a table", data)
    known = [k for k in schema if k != "*"] + list(DOC_KEYS)
    for key, node in data.items():
        name = _dotted(prefix, key)
        if key in schema:
            check_value(node, schema[key], file, name)
        elif key in DOC_KEYS:
            check_value(node, "str", file, name)
        elif "*" in schema:
            check_value(node, schema["*"], file, name)
        else:
            listed = ", ".join(known[:14]) + (", ..." if len(known) > 14 else "")
            where = f"[{prefix}]" if prefix else "the top level"
            raise InputError(
                file,
                name,
                f"a key known at {where}" + (did_you_mean(key, known) or f" (one of {listed})"),
                "an unknown key",
            )


def file_sha256(path: str | Path) -> str:
    """SHA-256 of a file's bytes (provenance of inputs).

    Hashed once per process for the same file version: a step checks an input's hash against
    the provenance of another input and then records it in its own (the stress step hashed the
    240 MB flex artifact twice, 0.35 s each); a rewritten file (another inode, size or
    modification time) is hashed again."""
    st = os.stat(path)
    return _sha256_of(os.path.realpath(path), st.st_ino, st.st_size, st.st_mtime_ns)


@lru_cache(maxsize=256)
def _sha256_of(path: str, inode: int, size: int, mtime_ns: int) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()
