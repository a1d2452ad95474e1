#!/usr/bin/env python3
"""scripts/check-layers passes on the tree and fails, naming file and line, on each kind of
violation planted into a copy of it: an upward include, an include across sibling layers, a
public header that includes an internal one, Bullet outside sim/bullet, a source without its
header."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CHECK = os.path.join(ROOT, "scripts", "check-layers")


def run(root):
    p = subprocess.run([sys.executable, CHECK, "--root", root], capture_output=True, text=True)
    return p.returncode, p.stdout


class CheckLayers(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="layers.")
        for top in ("src", "include", "bench"):
            shutil.copytree(os.path.join(ROOT, top), os.path.join(self.dir, top))

    def tearDown(self):
        shutil.rmtree(self.dir)

    def plant(self, rel, line):
        path = os.path.join(self.dir, rel)
        with open(path, "a", encoding="utf-8") as f:
            f.write(line + "\n")
        with open(path, encoding="utf-8") as f:
            return sum(1 for _ in f)

    def assert_refused(self, rel, line, fragment):
        number = self.plant(rel, line)
        code, out = run(self.dir)
        self.assertEqual(code, 1, out)
        self.assertIn(f"{rel}:{number}: {fragment}", out)

    def test_the_tree_passes(self):
        code, out = run(ROOT)
        self.assertEqual(code, 0, out)
        code, out = run(self.dir)
        self.assertEqual(code, 0, out)

    def test_an_upward_include_fails(self):
        self.assert_refused("src/io/csv_reader.hpp", '#include "foresight/detect/detector.hpp"',
                            'upward include of "foresight/detect/detector.hpp"')

    def test_a_sibling_include_fails(self):
        self.assert_refused("src/sensor/ir_lookup.cpp", '#include "foresight/control/fault.hpp"',
                            'include of "foresight/control/fault.hpp" across sibling layers '
                            "sensor and control")

    def test_a_public_header_with_an_internal_include_fails(self):
        self.assert_refused("include/foresight/model/scene.hpp", '#include "io/csv_reader.hpp"',
                            'public header includes internal "io/csv_reader.hpp"')

    def test_bullet_outside_its_folder_fails(self):
        self.assert_refused("src/sim/kinematic_simulator.cpp", "#include <btBulletDynamicsCommon.h>",
                            "Bullet (<btBulletDynamicsCommon.h>) in layer sim")

    def test_a_public_function_without_its_export_fails(self):
        self.assert_refused("include/foresight/predict/predictor.hpp",
                            "double unexported_rate(int samples);",
                            "public function unexported_rate without FORESIGHT_API")

    def test_a_source_without_its_header_fails(self):
        path = os.path.join(self.dir, "src", "detect", "orphan.cpp")
        open(path, "w").close()
        code, out = run(self.dir)
        self.assertEqual(code, 1)
        self.assertIn("src/detect/orphan.cpp:1: no header orphan.hpp in layer detect", out)


if __name__ == "__main__":
    unittest.main()
