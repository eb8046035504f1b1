"""The README's Python example (Examples/Python/planar_cvt.py) run by
/usr/bin/python3 against the wrapped module of the build tree, or of a
`cmake --install` of it, with nothing else on the module search paths.

    GuideExample.py build   PYTHONPATH_DIR OUTPUT_DIR
    GuideExample.py install BUILD_DIR CMAKE OUTPUT_DIR

The child interpreter gets a clean environment (no LD_LIBRARY_PATH): the
package must find its libraries by itself (the installed ones through their
RUNPATH). Checks where vtkcvt came from, and the example's files and
numbers: 400 cells, masses summing to the integral of 1 + x^2 over the
rectangle minus the 40-gon hole (exact: the filter's quadrature is of
degree 5)."""
import math
import os
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "..", "Examples", "Python", "planar_cvt.py")
MODE = sys.argv[1]


def triangle_integral_x2(a, b, c):
    """Integral of x^2 over a triangle: A/6 (sum x_i^2 + sum x_i x_j)."""
    area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]))
    xs = (a[0], b[0], c[0])
    return area / 6.0 * (sum(x * x for x in xs) + xs[0] * xs[1] + xs[1] * xs[2] + xs[2] * xs[0]), area


def expected_mass():
    rect = 3.0 * (4.0 + 64.0 / 3.0)  # int_0^4 (1 + x^2) dx * 3
    centre = (1.2, 1.5)
    hole = [(1.2 + 0.6 * math.cos(2 * math.pi * k / 40), 1.5 + 0.6 * math.sin(2 * math.pi * k / 40))
            for k in range(40)]
    removed = 0.0
    for k in range(40):
        ix2, area = triangle_integral_x2(centre, hole[k], hole[(k + 1) % 40])
        removed += area + ix2
    return rect - removed


class GuideExample(unittest.TestCase):
    def setUp(self):
        if MODE == "install":
            build, cmake, self.output = sys.argv[2], sys.argv[3], sys.argv[4]
            self.prefix = os.path.join(self.output, "prefix")
            subprocess.run([cmake, "--install", build, "--prefix", self.prefix], check=True,
                           stdout=subprocess.DEVNULL)
            self.path = os.path.join(self.prefix, "lib", "python3", "dist-packages")
        else:
            self.path, self.output = sys.argv[2], sys.argv[3]
            self.prefix = os.path.dirname(os.path.dirname(os.path.dirname(self.path)))
        self.env = {k: v for k, v in os.environ.items()
                    if k not in ("PYTHONPATH", "LD_LIBRARY_PATH", "PYTHONHOME")}
        self.env["PYTHONPATH"] = self.path

    def python(self, *args):
        return subprocess.run(["/usr/bin/python3", *args], env=self.env, capture_output=True,
                              text=True, timeout=120)

    def test_module_and_example(self):
        where = self.python("-c", "import vtkcvt; print(vtkcvt.__file__)")
        self.assertEqual(where.returncode, 0, where.stderr)
        self.assertTrue(os.path.realpath(where.stdout.strip()).startswith(os.path.realpath(self.path)),
                        where.stdout)
        files = os.path.join(self.output, "example")
        run = self.python(EXAMPLE, files)
        self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
        self.assertIn("gradient tolerance reached", run.stdout)
        check = self.python("-c", """
import sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
r = vtkXMLPolyDataReader(); r.SetFileName(sys.argv[1]); r.Update()
c = r.GetOutput().GetCellData()
ids = {int(c.GetArray("SiteId").GetValue(i)) for i in range(c.GetArray("SiteId").GetNumberOfTuples())}
m = c.GetArray("Mass")
print(len(ids), repr(sum(m.GetValue(i) for i in range(m.GetNumberOfTuples()))))
""", os.path.join(files, "cells.vtp"))
        self.assertEqual(check.returncode, 0, check.stderr)
        sites, mass = check.stdout.split()
        self.assertEqual(int(sites), 400)
        self.assertAlmostEqual(float(mass), expected_mass(), delta=1e-9 * expected_mass())
        for name in ("sites.vtp", "history.csv"):
            self.assertGreater(os.path.getsize(os.path.join(files, name)), 100, name)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
