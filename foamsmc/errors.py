"""The one exception type for bad input: it names the file, the key or line, and what was expected."""

from __future__ import annotations


class InputError(ValueError):
    """Bad user input (a card, a case, a CSV file, a command-line override).

    The message always starts with where the problem is (``file``, then
    ``key`` and/or ``line`` when known) so that a user can go straight to it.
    """

    def __init__(self, message: str, *, file: str | None = None, key: str | None = None,
                 line: int | None = None):
        self.file, self.key, self.line, self.reason = file, key, line, message
        where = []
        if file:
            where.append(f"{file}" + (f":{line}" if line else ""))
        elif line:
            where.append(f"line {line}")
        if key:
            where.append(f"key '{key}'")
        super().__init__(": ".join(where + [message]) if where else message)
