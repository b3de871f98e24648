"""Reading YAML with line numbers, applying ``--set`` overrides, and turning
pydantic's validation errors into :class:`~foamsmc.errors.InputError` messages
that name the file, the key, the line and what was expected."""

from __future__ import annotations

import copy
import math
import re
import sys
from pathlib import Path
from typing import Any, TypeVar

import pydantic
import yaml

from foamsmc.errors import InputError
from foamsmc.tables import read_text

Model = TypeVar("Model", bound=pydantic.BaseModel)

#: Limits of a YAML case or card (docs/refuses.md): a case nests 6 levels and holds a few
#: hundred values; PyYAML composes nested collections recursively (3000 '[' overflow the stack)
#: and an alias repeats a whole value wherever it is used (9 levels of 9 aliases are 387
#: million values, the "billion laughs"), so both are counted before a document is composed.
MAX_DEPTH = 32
MAX_NODES = 200_000
MAX_BYTES = 10_000_000


#: Numbers as YAML 1.2 (and JSON, and every engineer) writes them: ``1e-3`` is a number (YAML
#: 1.1, PyYAML's default, reads it as the text '1e-3'), ``010`` is ten (not octal 8) and
#: ``1:30`` is text (not sexagesimal 90).  A quoted number stays text, refused where a number
#: is expected.
INT = re.compile(r"[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+")
FLOAT = re.compile(r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                   r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)")


class Loader(yaml.SafeLoader):
    """PyYAML's safe loader with YAML 1.2's numbers (:data:`INT`, :data:`FLOAT`)."""

    def construct_yaml_int(self, node):
        value = self.construct_scalar(node)
        sign = -1 if value.startswith("-") else 1
        digits = value.lstrip("+-")
        if digits.startswith("0x"):
            return sign * int(digits[2:], 16)
        if digits.startswith("0o"):
            return sign * int(digits[2:], 8)
        return sign * int(digits, 10)

    def construct_object(self, node, deep=False):
        try:
            return super().construct_object(node, deep)
        except (ValueError, OverflowError) as exc:  # e.g. '!!int 0b1', 5000 digits: the line
            raise yaml.constructor.ConstructorError(None, None, _cut(str(exc)),
                                                    node.start_mark) from None


Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers
            if tag not in ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float",
                           "tag:yaml.org,2002:bool")]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()}
#: Booleans as YAML 1.2's core schema writes them: true and false only (docs/refuses.md: a
#: switch is true or false); yes, no, on, off, y and n are text (YAML 1.1 read them as
#: booleans, so ``processors: yes`` was 1 and ``inertia: on`` was true).
BOOL = re.compile(r"true|True|TRUE|false|False|FALSE")
Loader.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(f"^(?:{BOOL.pattern})$"),
                             list("tTfF"))
Loader.add_implicit_resolver("tag:yaml.org,2002:int", re.compile(f"^(?:{INT.pattern})$"),
                             list("-+0123456789"))
Loader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(f"^(?:{FLOAT.pattern})$"),
                             list("-+0123456789."))
for first in "0123456789":               # the timestamp after the numbers, as before
    r = Loader.yaml_implicit_resolvers[first]
    r.sort(key=lambda t: t[0] == "tag:yaml.org,2002:timestamp")
Loader.add_constructor("tag:yaml.org,2002:int", Loader.construct_yaml_int)


def load(text: str, file: str) -> tuple[Any, yaml.Node | None]:
    """The data and the composed node graph of one YAML document.

    Refused with an InputError naming ``file`` and the line: nesting deeper than
    :data:`MAX_DEPTH`, more than :data:`MAX_NODES` values once aliases are expanded, an alias
    inside its own anchor, a key given twice in one mapping (also through a merge key
    ``<<``).  YAML's own errors are raised as ``yaml.YAMLError``.  The data are a tree: a
    value an alias repeats is a copy (an override of one does not change the other).
    """
    _count(text, file)
    loader = Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None, None
        merges = _merge_keys(node)
        data = loader.construct_document(node)
        _refuse_duplicates(node, file, loader, merges)
    finally:
        loader.dispose()
    return _unshare(data), node


def _cut(text: str, n: int = 200) -> str:
    return text if len(text) <= n else text[:n] + "..."


def _count(text: str, file: str) -> None:
    """Refuse a document nested deeper than MAX_DEPTH or expanding to more than MAX_NODES
    values (through aliases), from its event stream (the parser is not recursive)."""
    size: dict[str, tuple[int, int]] = {}        # anchor: (values, depth of its collections)
    open_: set[str] = set()                      # anchors of collections not yet closed
    stack: list[list] = []                       # per open collection: [values, depth, anchor]
    total = 0

    def add(n: int, depth: int, line: int, alias: str | None = None) -> None:
        nonlocal total
        total += n
        if total > MAX_NODES:
            via = f" (the alias *{alias} repeats {n} values)" if alias else ""
            raise InputError(f"more than {MAX_NODES} values{via}: a case or card holds a few "
                             "hundred; put large tables in CSV files", file=file, line=line)
        if len(stack) + depth > MAX_DEPTH:
            via = f" (through the alias *{alias})" if alias else ""
            raise InputError(f"nested deeper than {MAX_DEPTH} levels{via}: a case or card "
                             "nests fewer than 10", file=file, line=line)
        if stack:
            stack[-1][0] += n
            stack[-1][1] = max(stack[-1][1], depth)

    for ev in yaml.parse(text, Loader=Loader):
        line = ev.start_mark.line + 1 if ev.start_mark else None
        if isinstance(ev, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
            add(1, 1, line)
            stack.append([1, 0, ev.anchor])
            if ev.anchor:
                open_.add(ev.anchor)
        elif isinstance(ev, yaml.CollectionEndEvent):
            n, depth, anchor = stack.pop()
            if stack:                             # (the values are counted in total already)
                stack[-1][0] += n
                stack[-1][1] = max(stack[-1][1], depth + 1)
            if anchor:
                size[anchor] = (n, depth + 1)
                open_.discard(anchor)
        elif isinstance(ev, yaml.ScalarEvent):
            add(1, 0, line)
            if ev.anchor:
                size[ev.anchor] = (1, 0)
        elif isinstance(ev, yaml.AliasEvent):
            if ev.anchor in open_:
                raise InputError(f"the alias *{ev.anchor} is inside its own anchor "
                                 f"&{ev.anchor}: a value cannot contain itself", file=file,
                                 line=line)
            if ev.anchor not in size:
                raise InputError(f"the alias *{ev.anchor} has no anchor &{ev.anchor} before it",
                                 file=file, line=line)
            n, depth = size[ev.anchor]
            add(n, depth, line, ev.anchor)


def _merge_keys(node: yaml.Node) -> dict[int, tuple[int, set[int]]]:
    """For every mapping with a merge key ``<<``: (its line, the ids of its own key nodes),
    noted before the constructor flattens the merges into the mapping."""
    out, seen, todo = {}, set(), [node]
    while todo:
        n = todo.pop()
        if id(n) in seen:
            continue
        seen.add(id(n))
        if isinstance(n, yaml.MappingNode):
            merge = [k for k, _ in n.value if k.tag == "tag:yaml.org,2002:merge"]
            if merge:
                out[id(n)] = (merge[0].start_mark.line + 1, {id(k) for k, _ in n.value})
            todo.extend(v for pair in n.value for v in pair)
        elif isinstance(n, yaml.SequenceNode):
            todo.extend(n.value)
    return out


def _unshare(value: Any) -> Any:
    """``value`` with every mapping and list its own (an alias's value is a copy)."""
    if isinstance(value, dict):
        return {k: _unshare(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_unshare(v) for v in value]
    return value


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


def _refuse_duplicates(node: yaml.Node, file: str, loader: yaml.SafeLoader,
                       merges: dict | None = None) -> None:
    """A key given twice in one mapping is an error (PyYAML keeps the last one silently),
    also when a merge key ``<<`` brings it in, or when it is written differently (``True`` and
    ``true``, ``1`` and ``0x1`` are the same key)."""
    merges = merges or {}
    seen_nodes, todo = set(), [node]
    while todo:
        n = todo.pop()
        if id(n) in seen_nodes:
            continue
        seen_nodes.add(id(n))
        if isinstance(n, yaml.MappingNode):
            seen: dict = {}
            merge_line, own = merges.get(id(n), (None, None))
            for k, v in n.value:
                key = loader.construct_object(k, deep=True) if isinstance(k, yaml.ScalarNode) \
                    else id(k)
                try:
                    first = seen.get(key)
                except TypeError:                      # unhashable: refused by the loader
                    first = None
                if first is not None:
                    first_node, first_line = first
                    via = ""
                    if own is not None and not (id(k) in own and id(first_node) in own):
                        via = (f", brought in by the merge key '<<' on line {merge_line}: a "
                               "key written beside a merge must not repeat one of its keys")
                    raise InputError(f"key '{k.value}' given twice (first on line "
                                     f"{first_line}{via})", file=file,
                                     line=k.start_mark.line + 1)
                try:
                    seen[key] = (k, k.start_mark.line + 1)
                except TypeError:
                    pass
                todo.append(v)
        elif isinstance(n, yaml.SequenceNode):
            todo.extend(n.value)


class Document:
    """A YAML mapping read from a file, with the line of every key."""

    def __init__(self, data: dict, file: str, lines: dict[tuple, int] | None = None):
        self.data, self.file, self.lines = data, file, lines or {}
        self.overridden: dict[tuple, str] = {}
        self.spliced: dict[tuple, "Document"] = {}     # documents read into this one, by key

    @classmethod
    def read(cls, path: str | Path) -> "Document":
        path = Path(path)
        if path.is_dir():
            raise InputError("is a folder, not a YAML file", file=str(path))
        if not path.is_file():
            raise InputError("not a regular file (a device, a pipe?)" if path.exists() else
                             "no such file", file=str(path))
        if path.stat().st_size > MAX_BYTES:
            raise InputError(f"{path.stat().st_size} bytes: more than a case or card holds "
                             f"(at most {MAX_BYTES // 1_000_000} MB; put large tables in CSV "
                             "files)", file=str(path))
        text = read_text(path, "a YAML file must be UTF-8")
        try:
            data, node = load(text, str(path))
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            raise InputError(f"not valid YAML: {getattr(exc, 'problem', None) or exc}",
                             file=str(path), line=mark.line + 1 if mark else None) from None
        if not isinstance(data, dict):
            raise InputError("expected a YAML mapping of keys to values at the top level",
                             file=str(path))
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
                raise InputError(f"--set expects dotted.key=value, got {_cut(repr(item))}",
                                 file=self.file)
            value = self.value(item)
            names = key.split(".")
            parts = tuple(_index(p) for p in names)
            shown, k = _cut(item), _cut(key)
            if len(parts) > MAX_DEPTH:
                raise InputError(f"--set {shown}: a key of more than {MAX_DEPTH} parts",
                                 file=self.file, key=k)
            node = doc.data
            for i, p in enumerate(parts):
                where = _cut(".".join(names[:i + 1]))
                if isinstance(node, list):
                    if not isinstance(p, int) or p >= len(node):
                        raise InputError(f"--set {shown}: '{where}' needs an index 0 ... "
                                         f"{len(node) - 1} of the list (in digits 0-9)",
                                         file=self.file, key=k)
                elif isinstance(p, int):
                    raise InputError(f"--set {shown}: '{where}': "
                                     f"'{_cut('.'.join(names[:i])) or 'the file'}' is not a "
                                     "list", file=self.file, key=k)
                if i == len(parts) - 1:
                    break
                nxt = node[p] if isinstance(node, list) else node.get(p)
                if nxt is None:
                    nxt = {}
                    node[p] = nxt
                if not isinstance(nxt, (dict, list)):
                    raise InputError(f"--set {k}: '{where}' holds a value, not a group of keys",
                                     file=self.file)
                node = nxt
            node[parts[-1]] = value
            doc.overridden[parts] = item
            doc._refuse_non_finite(value, parts)
        return doc

    def value(self, item: str) -> Any:
        """The value of a ``--set key=value`` item, read as YAML (text that is not YAML is
        taken as it is), within the limits of :func:`load`."""
        key, _, raw = item.partition("=")
        try:
            return load(raw, self.file)[0] if raw.strip() else None
        except yaml.YAMLError:
            return raw
        except InputError as exc:
            raise InputError(f"--set {_cut(item)}: {exc.reason}", file=self.file,
                             key=_cut(key.strip())) from None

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
            problems.append(f"key '{key}'{self._where(loc)}: {_reason(e, self._raw(loc))}")
        first = problems[0] if len(problems) == 1 else \
            f"{len(problems)} problems:\n  " + "\n  ".join(problems)
        return InputError(first, file=self.file)

    def _raw(self, loc: tuple) -> Any:
        """The value at ``loc`` as the document holds it (None if there is none)."""
        node = self.data
        for p in loc:
            if isinstance(node, dict) and p in node:
                node = node[p]
            elif isinstance(node, list) and isinstance(p, int) and 0 <= p < len(node):
                node = node[p]
            else:
                return None
        return node

    def _where(self, loc: tuple) -> str:
        for parts, item in self.overridden.items():
            if loc[:len(parts)] == parts or parts[:len(loc)] == loc:
                return f" (from --set {_cut(item)})"
        for key, inner in self.spliced.items():
            if loc[:len(key)] == key:               # a value of the card the case names
                line = inner.line(loc[len(key):])
                return f" (in {inner.file}" + (f", line {line})" if line else ")")
        line = self.line(loc)
        return f" (line {line})" if line else ""


def _index(part: str) -> int | str:
    """A ``--set`` key part as a list index (ASCII decimal digits only: ``int`` reads '²' and
    '٣' too), else as a key."""
    if part.isascii() and part.isdigit():
        return int(part) if len(part) <= 9 else sys.maxsize     # (beyond any list)
    return part


class KeyValueError(ValueError):
    """A model validator's complaint about one of its keys (``key`` dotted, from the model
    validated), so that the message names that key and its line or --set."""

    def __init__(self, key: str, message: str):
        super().__init__(message)
        self.key = key


def _reason(e: dict, raw: Any = None) -> str:
    kind, msg = e["type"], e["msg"]
    if kind == "extra_forbidden":
        return "unknown key (check the spelling; see docs/ for the allowed keys)"
    if kind == "missing":
        return "missing value"
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        si = " (in SI units)" if isinstance(raw, str) else ""     # a quantity, read in SI
        msg = f"{msg}{si}, got {_cut(repr(e.get('input')))} (the bounds: docs/refuses.md)"
    return msg
