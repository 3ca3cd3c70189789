# SPDX-License-Identifier: GPL-3.0-or-later
"""tools/analysis/accuracy_cost: the pieces of its error measures that can be checked by hand."""
import math
import unittest

import numpy as np

from tools.analysis import accuracy_cost as ac


class KsDistance(unittest.TestCase):
    def test_same_sample_is_zero_disjoint_is_one(self):
        a = np.array([1.0, 2.0, 3.0])
        self.assertEqual(ac.ks_distance(a, a), 0.0)
        self.assertEqual(ac.ks_distance(a, a + 10), 1.0)

    def test_half_shift(self):
        self.assertAlmostEqual(ac.ks_distance(np.arange(4.0), np.arange(2.0, 6.0)), 0.5)

    def test_empty_is_nan(self):
        self.assertTrue(math.isnan(ac.ks_distance(np.array([]), np.array([1.0]))))


class InternalForces(unittest.TestCase):
    def test_uniaxial_tension_pulls_the_nodes_inward(self):
        # Right triangle (0,0), (1,0), (0,1) under sigma_xx = s: f0 = (s/2, 0), f1 = (-s/2, 0),
        # f2 = 0 (-1/2 sum of sigma n L over each node's two edges), and the forces sum to zero.
        x = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
        f = ac.internal_forces(x, x, np.array([[0, 1, 2]]), np.array([[2.0, 0.0, 0.0]]))
        np.testing.assert_allclose(f, [[1.0, 0.0], [-1.0, 0.0], [0.0, 0.0]], atol=1e-15)

    def test_uniform_stress_on_a_patch_leaves_interior_nodes_free(self):
        # Four triangles around a centre node: a uniform stress gives it no net force.
        x = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]])
        tri = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
        s = np.tile([1.0, -2.0, 0.5], (4, 1))
        f = ac.internal_forces(x, x, tri, s)
        np.testing.assert_allclose(f[4], [0.0, 0.0], atol=1e-14)
        np.testing.assert_allclose(f.sum(axis=0), [0.0, 0.0], atol=1e-14)


class Answers(unittest.TestCase):
    def test_hertz_and_wave_speeds(self):
        b, P = ac.hertz_exact()
        self.assertAlmostEqual(b * 1e3, 0.9994, places=3)   # hertz.toml's header: 1.00 mm
        self.assertAlmostEqual(P, 431.0, delta=0.1)
        self.assertAlmostEqual(ac.p_wave_speed(10e6, 0.3, 1000, "strain"), 116.0, delta=0.05)
        self.assertAlmostEqual(ac.p_wave_speed(10e6, 0.3, 1000, "stress"), 104.8, delta=0.05)


if __name__ == "__main__":
    unittest.main()
