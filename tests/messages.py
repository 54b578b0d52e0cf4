"""Facts in messages, not their wording.

A test of a message asserts what the message must tell (the parameter, key path, option or
command-line argument it names; the offending value; the allowed range or choices), not the
sentence around them, so that rewording a message breaks no test:

    assert_names(message, "elements", 0, "1 ..")

    with raises(BadInput, "spectral_radius", 1.5) as info:
        simulate(Pendulum(), spectral_radius=1.5)

A fact is found as a token of the message: a text fact (surrounding quotes or backticks dropped, so
``"'elements'"`` and ``"elements"`` are the same fact) must not run on into a letter, digit or
underscore (``"step"`` is not found in ``"steps"`` nor in ``"time_step"``; ``"--out"`` not in
``"---out"``), and white space between its words and signs matches any white space or none (``"1 .."``
and ``"1.."`` are found in ``"1..10"`` and in ``"1 .. 10"``); quoting and punctuation around it do not matter. A number
fact (int or float, not bool) is found as any number of the message equal to it to six significant
digits, however written (``0.00016`` in ``"1.6e-04"``; ``math.inf`` in ``"inf"``; ``math.nan`` in
``"nan"``).
"""
from __future__ import annotations

import contextlib
import math
import re

import pytest

__all__ = ["assert_names", "names", "numbers", "raises"]

_QUOTES = "'\"`"
_WORD = "A-Za-z0-9_"
#: A number as messages write it: 3, -1, 2.5, .5, 1e-06, 1.6E+04, inf, -inf, nan.
_NUMBER = re.compile(rf"(?<![{_WORD}.])[-+]?(?:(?:\d+(?:\.\d+)?|\.\d+)(?:[eE][-+]?\d+)?|inf|nan)(?![{_WORD}])",
                     re.IGNORECASE)


def numbers(message) -> list[float]:
    """The numbers that ``message`` (a string or an exception) states, in order, however written."""
    message, found = str(message), []
    for token in _NUMBER.findall(message):
        try:
            found.append(float(token))
        except (ValueError, OverflowError):     # pragma: no cover - the pattern reads only numbers
            pass
    return found


def _same_number(a: float, b: float) -> bool:
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    return math.isclose(a, b, rel_tol=5e-6, abs_tol=0.0)


def _text_pattern(fact: str) -> re.Pattern:
    text = fact.strip().strip(_QUOTES) or fact.strip()      # "''" (an empty name shown) is itself the fact
    if not text:
        raise ValueError(f"an empty fact ({fact!r}) is in every message: name something")
    body = r"\s*".join(re.escape(part) for part in re.findall(rf"[{_WORD}]+|\S", text))
    before = rf"(?<![{_WORD}-])" if text[0] == "-" else rf"(?<![{_WORD}])" if re.match(rf"[{_WORD}]", text[0]) else ""
    after = rf"(?![{_WORD}])" if re.match(rf"[{_WORD}]", text[-1]) else ""
    return re.compile(before + body + after)


def names(message, fact) -> bool:
    """Whether ``message`` (a string or an exception) holds ``fact`` as a token."""
    message = str(message)
    if isinstance(fact, (int, float)) and not isinstance(fact, bool):
        return any(_same_number(float(fact), found) for found in numbers(message))
    return _text_pattern(str(fact)).search(message) is not None


def assert_names(message, *facts) -> str:
    """Assert that ``message`` (a string or an exception) holds every one of ``facts`` as a token
    (see the module's docstring); returns the message, a string."""
    if not facts:
        raise ValueError("assert_names needs at least one fact to look for")
    message = str(message)
    missing = [fact for fact in facts if not names(message, fact)]
    assert not missing, f"the message does not name {missing!r}: {message!r}"
    return message


@contextlib.contextmanager
def raises(expected, *facts):
    """``pytest.raises(expected)`` whose exception's message names every one of ``facts``."""
    with pytest.raises(expected) as info:
        yield info
    assert_names(info.value, *facts)
