"""Reading YAML with line numbers, applying ``--set`` overrides, and turning
pydantic's validation errors into :class:`~foamsmc.errors.InputError` messages
that name the file, the key, the line and what was expected."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, TypeVar

import pydantic
import yaml

from foamsmc.errors import InputError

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


class Document:
    """A YAML mapping read from a file, with the line of every key."""

    def __init__(self, data: dict, file: str, lines: dict[tuple, int] | None = None):
        self.data, self.file, self.lines = data, file, lines or {}
        self.overridden: dict[tuple, str] = {}

    @classmethod
    def read(cls, path: str | Path) -> "Document":
        path = Path(path)
        if not path.is_file():
            raise InputError("no such file", file=str(path))
        text = path.read_text()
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
        return cls(data, str(path), _lines(node) if node is not None else {})

    def line(self, loc: tuple) -> int | None:
        """Line of the deepest key of ``loc`` found in the file."""
        for n in range(len(loc), 0, -1):
            if loc[:n] in self.lines:
                return self.lines[loc[:n]]
        return None

    def override(self, assignments: list[str] | None) -> "Document":
        """A copy with ``dotted.key=value`` assignments applied (values read as YAML scalars)."""
        doc = Document(copy.deepcopy(self.data), self.file, self.lines)
        doc.overridden = dict(self.overridden)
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
            for i, p in enumerate(parts[:-1]):
                nxt = node.get(p) if isinstance(node, dict) else None
                if nxt is None:
                    nxt = {}
                    node[p] = nxt
                if not isinstance(nxt, (dict, list)):
                    raise InputError(f"--set {key}: '{'.'.join(map(str, parts[:i + 1]))}' "
                                     f"holds a value, not a group of keys", file=self.file)
                node = nxt
            node[parts[-1]] = value
            doc.overridden[parts] = item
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
            key = ".".join(str(p) for p in loc)
            problems.append(f"key '{key}'{self._where(loc)}: {_reason(e)}")
        first = problems[0] if len(problems) == 1 else \
            f"{len(problems)} problems:\n  " + "\n  ".join(problems)
        return InputError(first, file=self.file)

    def _where(self, loc: tuple) -> str:
        for parts, item in self.overridden.items():
            if loc[:len(parts)] == parts or parts[:len(loc)] == loc:
                return f" (from --set {item})"
        line = self.line(loc)
        return f" (line {line})" if line else ""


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
