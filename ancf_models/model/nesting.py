"""How deep a TOML text nests its arrays and inline tables, found before Python's TOML reader
(which is recursive, so that arrays 1000 deep are a RecursionError) reads it."""
from __future__ import annotations

import re

from ..errors import BadInput
from .input_limits import MAX_NESTING

#: What check_nesting looks at: TOML's comments and strings (whose brackets do not nest), brackets.
_TOKENS = re.compile("|".join((
    r"#[^\n]*",                     # a comment
    r'"""(?:\\.|[^\\])*?"""',       # a multi-line basic string
    r"'''.*?'''",                   # a multi-line literal string
    r'"(?:\\.|[^"\\\n])*"',         # a basic string
    r"'[^'\n]*'",                   # a literal string
    r"[\[\]{}]",                    # a bracket
)), re.DOTALL)


def check_nesting(text: str, prefix: str = "") -> None:
    """ValueError (its message starting with ``prefix``) if the TOML ``text`` nests arrays and
    inline tables deeper than :data:`~.limits.MAX_NESTING`: Python's TOML reader is recursive.
    Brackets inside strings and comments are not counted."""
    depth = 0
    for token in _TOKENS.finditer(text):
        bracket = token.group()
        if bracket in ("[", "{"):
            depth += 1
            if depth > MAX_NESTING:
                line = text.count("\n", 0, token.start()) + 1
                raise BadInput(f"{prefix}line {line}: arrays and tables nested deeper than {MAX_NESTING}, "
                                 f"the most a mechanism file may nest")
        elif bracket in ("]", "}"):
            depth = max(0, depth - 1)
