"""The demo's pictures are produced: runs Examples/Pictures/make_pictures.sh
(as scripts/demo.sh does) and checks every file it promises: there, of a
non-trivial size, and each PNG a real image of the expected dimensions.

    TestDemoPictures.py MAKE_PICTURES_SH BUILD_DIR OUTPUT_DIR
"""
import os
import struct
import subprocess
import sys
import unittest

SCRIPT, BUILD, OUT = sys.argv[1], sys.argv[2], sys.argv[3]


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


class DemoPictures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        for name in os.listdir(OUT) if os.path.isdir(OUT) else []:
            if name.endswith((".png", ".vtp", ".csv")):
                os.remove(os.path.join(OUT, name))
        cls.run_result = subprocess.run(["bash", SCRIPT, BUILD, OUT], capture_output=True,
                                        text=True, timeout=540)

    def test_script_succeeds(self):
        self.assertEqual(self.run_result.returncode, 0,
                         self.run_result.stdout + self.run_result.stderr)

    def test_pictures(self):
        # name: (width, height, smallest plausible size in bytes)
        for name, (w, h, least) in {"cells.png": (1400, 1200, 100000),
                                    "example3_cells.png": (2990, 700, 250000),
                                    "convergence.png": (1320, 935, 50000),
                                    "remeshed_surface.png": (1600, 800, 150000)}.items():
            path = os.path.join(OUT, name)
            self.assertTrue(os.path.isfile(path), name)
            self.assertEqual(png_size(path), (w, h), name)
            self.assertGreater(os.path.getsize(path), least, name)

    def test_data_files(self):
        for name, least in (("cells.vtp", 50000), ("sites.vtp", 10000), ("history.csv", 5000),
                            ("history/example3_lloyd.csv", 20000),
                            ("history/example3_l_bfgs_7_.csv", 5000),
                            ("bunny_remesh.vtp", 20000)):
            path = os.path.join(OUT, name)
            self.assertTrue(os.path.isfile(path), name)
            self.assertGreater(os.path.getsize(path), least, name)
        self.assertIn("non-hexagonal cells", self.run_result.stdout)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
