"""Names: printable curve names and unique names and ids."""

from __future__ import annotations

import re

# lone surrogates, NUL and the other C0/C1 controls (terminal escapes) in names
_UNPRINTABLE = re.compile("[\x00-\x1f\x7f-\x9f\ud800-\udfff]")


def clean_name(name: str) -> str:
    """A name safe to print, encode and put in files: unprintables become U+FFFD.

    >>> clean_name("a\\x1b[2Jb")
    'a\\ufffd[2Jb'
    """
    return _UNPRINTABLE.sub("\ufffd", name)


def unique(base: str, used: set[str]) -> str:
    """``base``, or ``base-2``, ``base-3``, ... the first not in ``used`` (then added to it).

    >>> used = {"a"}
    >>> unique("a", used), unique("a", used), unique("b", used)
    ('a-2', 'a-3', 'b')
    """
    name, k = base, 1
    while name in used:
        k += 1
        name = f"{base}-{k}"
    used.add(name)
    return name
