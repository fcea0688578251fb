"""A reference for loops inside one cubic segment: exact rationals from the stored floats,
then 60-digit decimals (test-only; independent of spline.analysis.crossings.loops)."""

from decimal import Decimal, localcontext
from fractions import Fraction


def exact_loop_size(seg):
    """The largest distance from a segment's self-crossing to its loop's arc, in exact
    rationals and 60-digit decimals from the stored floats (0: no loop)."""
    p = [[Fraction(float(v)) for v in point] for point in seg]
    a1 = [3 * (p[1][d] - p[0][d]) for d in (0, 1)]
    a2 = [3 * (p[0][d] - 2 * p[1][d] + p[2][d]) for d in (0, 1)]
    a3 = [p[3][d] - p[0][d] + 3 * (p[1][d] - p[2][d]) for d in (0, 1)]
    c = a3[0] * a2[1] - a3[1] * a2[0]
    if c == 0:
        return 0.0
    big = -(a3[0] * a1[1] - a3[1] * a1[0]) / c
    n3 = a3[0] ** 2 + a3[1] ** 2
    prod = big**2 + (a3[0] * a1[0] + a3[1] * a1[1] + big * (a3[0] * a2[0] + a3[1] * a2[1])) / n3
    disc = big**2 - 4 * prod
    if disc <= 0:
        return 0.0
    with localcontext() as ctx:
        ctx.prec = 60

        def dec(q):
            return Decimal(q.numerator) / Decimal(q.denominator)

        root = dec(disc).sqrt()
        s, u = (dec(big) + root) / 2, (dec(big) - root) / 2
        if u < 0 or s > 1:
            return 0.0
        coeff = [[dec(p[0][d]), dec(a1[d]), dec(a2[d]), dec(a3[d])] for d in (0, 1)]

        def at(t):
            return [((c3 * t + c2) * t + c1) * t + c0 for c0, c1, c2, c3 in coeff]

        cross = at(s)
        far = max(
            sum((q - r) ** 2 for q, r in zip(at(u + (s - u) * k / 64), cross, strict=True))
            for k in range(1, 64)
        )
        return float(far.sqrt())
