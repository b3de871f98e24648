"""Reading YAML with line numbers, applying ``--set`` overrides, and turning
pydantic's validation errors into :class:`~foamsmc.errors.InputError` messages
that name the file, the key, the line and what was expected."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any, TypeVar

import pydantic
import yaml

from foamsmc.errors import InputError
from foamsmc.tables import read_text

Model = TypeVar("Model", bound=pydantic.BaseModel)


def _lines(node: yaml.Node, path: tuple = (), out: dict | None = None) -> dict[tuple, int]:
    """Map every key path of a composed YAML document to its 1-based line."""
    out = {} if out is None else out
    out.setdefault(path, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            p = path + (k.value,)
            out[p] = k.start_mark.line + 1
            _lines(v, p, out)
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _lines(v, path + (i,), out)
    return out


def _refuse_duplicates(node: yaml.Node | None, file: str) -> None:
    """A key given twice in one mapping is an error (PyYAML keeps the last one silently)."""
    if isinstance(node, yaml.MappingNode):
        seen: dict = {}
        for k, v in node.value:
            if k.value in seen:
                raise InputError(f"key '{k.value}' given twice (first on line {seen[k.value]})",
                                 file=file, line=k.start_mark.line + 1)
            seen[k.value] = k.start_mark.line + 1
            _refuse_duplicates(v, file)
    elif isinstance(node, yaml.SequenceNode):
        for v in node.value:
            _refuse_duplicates(v, file)


class Document:
    """A YAML mapping read from a file, with the line of every key."""

    def __init__(self, data: dict, file: str, lines: dict[tuple, int] | None = None):
        self.data, self.file, self.lines = data, file, lines or {}
        self.overridden: dict[tuple, str] = {}
        self.spliced: dict[tuple, "Document"] = {}     # documents read into this one, by key

    @classmethod
    def read(cls, path: str | Path) -> "Document":
        path = Path(path)
        if not path.is_file():
            raise InputError("no such file", file=str(path))
        text = read_text(path, "a YAML file must be UTF-8")
        try:
            node = yaml.compose(text, Loader=yaml.SafeLoader)
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            raise InputError(f"not valid YAML: {getattr(exc, 'problem', exc)}", file=str(path),
                             line=mark.line + 1 if mark else None) from None
        if not isinstance(data, dict):
            raise InputError("expected a YAML mapping of keys to values at the top level",
                             file=str(path))
        _refuse_duplicates(node, str(path))
        doc = cls(data, str(path), _lines(node) if node is not None else {})
        doc._refuse_non_finite(data, ())
        return doc

    def _refuse_non_finite(self, value: Any, loc: tuple) -> None:
        """Every number of the document finite (YAML reads .inf and .nan as floats)."""
        if isinstance(value, dict):
            for k, v in value.items():
                self._refuse_non_finite(v, loc + (k,))
        elif isinstance(value, list):
            for i, v in enumerate(value):
                self._refuse_non_finite(v, loc + (i,))
        elif isinstance(value, float) and not math.isfinite(value):
            key = ".".join(map(str, loc))
            raise InputError(f"{value!r} is not a finite number{self._where(loc)}",
                             file=self.file, key=key)

    def line(self, loc: tuple) -> int | None:
        """Line of the deepest key of ``loc`` found in the file."""
        for n in range(len(loc), 0, -1):
            if loc[:n] in self.lines:
                return self.lines[loc[:n]]
        return None

    def override(self, assignments: list[str] | None) -> "Document":
        """A copy with ``dotted.key=value`` assignments applied (values read as YAML scalars)."""
        doc = Document(copy.deepcopy(self.data), self.file, self.lines)
        doc.overridden, doc.spliced = dict(self.overridden), dict(self.spliced)
        for item in assignments or []:
            key, sep, raw = item.partition("=")
            key = key.strip()
            if not sep or not key:
                raise InputError(f"--set expects dotted.key=value, got {item!r}", file=self.file)
            try:
                value = yaml.safe_load(raw) if raw.strip() else None
            except yaml.YAMLError:
                value = raw
            parts = tuple(int(p) if p.isdigit() else p for p in key.split("."))
            node = doc.data
            for i, p in enumerate(parts):
                where = ".".join(map(str, parts[:i + 1]))
                if isinstance(node, list):
                    if not isinstance(p, int) or p >= len(node):
                        raise InputError(f"--set {item}: '{where}' needs an index 0 ... "
                                         f"{len(node) - 1} of the list", file=self.file,
                                         key=key)
                elif isinstance(p, int):
                    raise InputError(f"--set {item}: '{where}': "
                                     f"'{'.'.join(map(str, parts[:i])) or 'the file'}' is not a "
                                     "list", file=self.file, key=key)
                if i == len(parts) - 1:
                    break
                nxt = node[p] if isinstance(node, list) else node.get(p)
                if nxt is None:
                    nxt = {}
                    node[p] = nxt
                if not isinstance(nxt, (dict, list)):
                    raise InputError(f"--set {key}: '{where}' "
                                     f"holds a value, not a group of keys", file=self.file)
                node = nxt
            node[parts[-1]] = value
            doc.overridden[parts] = item
            doc._refuse_non_finite(value, parts)
        return doc

    def validate(self, model: type[Model], **context) -> Model:
        """Validate against ``model``; any error becomes one InputError listing every problem."""
        try:
            return model.model_validate(self.data, context={"file": self.file, **context})
        except pydantic.ValidationError as exc:
            raise self.error(exc) from None

    def error(self, exc: pydantic.ValidationError) -> InputError:
        problems = []
        for e in exc.errors():
            loc = tuple(e["loc"])
            cause = (e.get("ctx") or {}).get("error")
            if isinstance(cause, KeyValueError):     # a model's check that names its key
                loc += tuple(cause.key.split("."))
            key = ".".join(str(p) for p in loc)
            problems.append(f"key '{key}'{self._where(loc)}: {_reason(e)}")
        first = problems[0] if len(problems) == 1 else \
            f"{len(problems)} problems:\n  " + "\n  ".join(problems)
        return InputError(first, file=self.file)

    def _where(self, loc: tuple) -> str:
        for parts, item in self.overridden.items():
            if loc[:len(parts)] == parts or parts[:len(loc)] == loc:
                return f" (from --set {item})"
        for key, inner in self.spliced.items():
            if loc[:len(key)] == key:               # a value of the card the case names
                line = inner.line(loc[len(key):])
                return f" (in {inner.file}" + (f", line {line})" if line else ")")
        line = self.line(loc)
        return f" (line {line})" if line else ""


class KeyValueError(ValueError):
    """A model validator's complaint about one of its keys (``key`` dotted, from the model
    validated), so that the message names that key and its line or --set."""

    def __init__(self, key: str, message: str):
        super().__init__(message)
        self.key = key


def _reason(e: dict) -> str:
    kind, msg = e["type"], e["msg"]
    if kind == "extra_forbidden":
        return "unknown key (check the spelling; see docs/ for the allowed keys)"
    if kind == "missing":
        return "missing value"
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        msg = f"{msg} (in SI units), got {e.get('input')!r}"
    return msg
