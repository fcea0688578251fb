"""cli/names.py: unique names against the plain rule, tried from -2 every time."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from cli.names import Unique


def plain(bases: list[str], taken: set[str]) -> list[str]:
    """The rule as stated: ``base``, else the first of ``base-2``, ``base-3``, ... not taken."""
    used, out = set(taken), []
    for base in bases:
        name, k = base, 1
        while name in used:
            k += 1
            name = f"{base}-{k}"
        used.add(name)
        out.append(name)
    return out


names = st.sampled_from(["a", "a-2", "a-3", "b", "a-2-2", "curve", "curve-1"])


@given(st.lists(names, max_size=60), st.sets(names, max_size=4))
def test_the_same_names_as_the_plain_rule(bases, taken):
    unique = Unique(taken)
    assert [unique(b) for b in bases] == plain(bases, taken)


def test_thirty_thousand_clashes_are_numbered_in_order():
    unique = Unique()
    got = [unique("same") for _ in range(30_000)]
    assert got[:3] == ["same", "same-2", "same-3"] and got[-1] == "same-30000"
    assert len(set(got)) == 30_000
