"""Names: printable curve names and unique names and ids."""

from __future__ import annotations

import re
from collections.abc import Iterable

# lone surrogates (a file name that is not UTF-8), NUL and the other C0/C1 controls
# (terminal escapes), the line and paragraph separators, and the format characters
# (Unicode category Cf, Unicode 14; the soft hyphen aside) that reorder or hide text:
# the bidi marks, embeddings, overrides and isolates, zero-width characters, the BOM,
# the tag characters
_UNPRINTABLE = re.compile(
    "[\x00-\x1f\x7f-\x9f\ud800-\udfff\u2028\u2029\u0600-\u0605\u061c\u06dd\u070f\u0890\u0891"
    "\u08e2\u180e\u200b-\u200f\u202a-\u202e\u2060-\u2064\u2066-\u206f\ufeff\ufff9-\ufffb"
    "\U000110bd\U000110cd\U00013430-\U00013438\U0001bca0-\U0001bca3\U0001d173-\U0001d17a"
    "\U000e0001\U000e0020-\U000e007f]"
)


def clean_name(name: str) -> str:
    """A name safe to print, encode and put in files: unprintables become U+FFFD.

    >>> clean_name("a\\x1b[2Jb\\u202e")
    'a\\ufffd[2Jb\\ufffd'
    """
    return _UNPRINTABLE.sub("\ufffd", name)


def shown_text(text: str) -> str:
    """``text`` (a file name, a message) safe on a terminal: unprintables as ``\\x..`` escapes.

    Unlike :func:`clean_name` it keeps what the character was, so that a user
    can still tell which file is meant.

    >>> print(shown_text("evil\\x1b[2J\\u202etxt.csv"), shown_text("b\\udcffd.csv"))
    evil\\x1b[2J\\u202etxt.csv b\\udcffd.csv
    """
    return _UNPRINTABLE.sub(_escaped, text)


def _escaped(match: re.Match[str]) -> str:
    code = ord(match[0])
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


class Unique:
    """Unique names: ``base``, else ``base-2``, ``base-3``, ... the first not given yet.

    Each base remembers the last suffix it gave, so ``m`` names cost about
    ``m`` set lookups however many share a base (restarting at ``-2`` for
    every clash cost ``m^2 / 2``).  The answers are those of trying ``-2``,
    ``-3``, ... from the start: a name once taken is never given back.

    >>> names = Unique({"a"})
    >>> names("a"), names("a"), names("b"), names("a-4"), names("a")
    ('a-2', 'a-3', 'b', 'a-4', 'a-5')
    """

    def __init__(self, taken: Iterable[str] = ()) -> None:
        self.taken = set(taken)
        self._last: dict[str, int] = {}

    def __call__(self, base: str) -> str:
        name, k = base, self._last.get(base, 1)
        while name in self.taken:
            k += 1
            name = f"{base}-{k}"
        if k > 1:
            self._last[base] = k
        self.taken.add(name)
        return name


def quote(text: str) -> str:
    """``repr`` of ``text`` cut to 40 characters, safe to put in a message."""
    return repr(text[:40]) + ("..." if len(text) > 40 else "")
