"""Binding.fit_pose against `cagelab fit-pose`: the same pins give the same cage pose; bad pins raise."""
import numpy as np

import cagelab
from cagelab_test_util import TempDirTestCase, data, obj_vertices, run_cli

CHARACTER = data("compare", "character.obj")
CAGE = data("compare", "cage.obj")
POSE = data("compare", "pose.obj")


class FitPoseLikeTheCommandLine(TempDirTestCase):
    def test_same_pose_as_the_command_line(self):
        character, cage, pose = cagelab.read_mesh(CHARACTER), cagelab.read_mesh(CAGE), cagelab.read_mesh(POSE)
        b = cagelab.bind(character, cage, "mvc")
        truth = b.deform(pose)
        indices = np.arange(0, character.vertex_count, 5)
        targets = truth[indices]
        pins = self.path("pins.txt")
        with open(pins, "w") as f:
            f.write("# vertex x y z\n")
            for i, t in zip(indices, targets):
                f.write(f"{i} {t[0]!r} {t[1]!r} {t[2]!r}\n")
        for locks, extra in ((None, []), ([2, 5], ["--lock", "2,5"])):
            with self.subTest(locks=locks):
                out = self.path("fitted.obj")
                run_cli("fit-pose", "--mesh", CHARACTER, "--cage", CAGE, "--targets", pins, *extra, "-o", out)
                P = b.fit_pose(indices, targets, locks=locks)
                self.assertEqual(P.shape, (cage.vertex_count, 3))
                np.testing.assert_allclose(P, obj_vertices(out), rtol=0, atol=1e-12)
                if locks:
                    np.testing.assert_array_equal(P[locks], cage.V[locks])
        # Many pins of a pose the cage reaches: the fit is close to it.
        P = b.fit_pose(np.arange(character.vertex_count), truth, stiffness=1e-6)
        self.assertLess(np.abs(b.deform(P) - truth).max(), 1e-3)

    def test_bad_pins(self):
        b = cagelab.bind(cagelab.read_mesh(CHARACTER), cagelab.read_mesh(CAGE), "mvc")
        n = b.vertex_count
        with self.assertRaisesRegex(cagelab.Error, "out of range"):
            b.fit_pose([0, n], np.zeros((2, 3)))
        with self.assertRaisesRegex(cagelab.Error, "pinned twice"):
            b.fit_pose([1, 1], np.zeros((2, 3)))
        with self.assertRaisesRegex(cagelab.Error, "no pinned vertices"):
            b.fit_pose(np.zeros(0, dtype=int), np.zeros((0, 3)))
        with self.assertRaises(ValueError):
            b.fit_pose([0, 1], np.zeros((3, 3)))
        with self.assertRaises(ValueError):
            b.fit_pose([0, 1], np.array([[0, 0, 0], [0, np.nan, 0]]))
        with self.assertRaises(ValueError):
            b.fit_pose([0.5], np.zeros((1, 3)))
        with self.assertRaises(ValueError):
            b.fit_pose([0], np.zeros((1, 3)), prior="stiff")
