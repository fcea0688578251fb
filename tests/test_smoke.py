import numpy as np

import spline


def test_three_points_case_i_parabola():
    # hand computation: m0 = 2(P1 - P0) - (P2 - P0)/2 = (1, 2); apex (0.5, 1)
    c = spline.build([[0, 0], [1, 1], [2, 0]])
    np.testing.assert_allclose(c.segments[0], [[0, 0], [1 / 3, 2 / 3], [2 / 3, 1], [1, 1]])
