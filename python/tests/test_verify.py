"""A run's files checked against its manifest: alm.verify_run, alm.load_run and alm plot name a
damaged file; a run without a manifest is read, and a file that does not parse is named with its
line."""
import os
import re
import subprocess
import tempfile
import unittest

import alm

CONFIGS = os.path.join(os.path.dirname(__file__), "..", "..", "configs")


class VerifiedRunTest(unittest.TestCase):
    def test_a_damaged_run_is_named_by_verify_run_load_run_and_plot(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "r")
            alm.run(os.path.join(CONFIGS, "particle.toml"), out, seed=2, explore__cloud_size=50)
            self.assertEqual(alm.verify_run(out), "verified")
            path = os.path.join(out, "summary.json")
            with open(path) as f:
                text = f.read()
            at = text.index('"seed": 2')
            with open(path, "w") as f:  # a number changed by hand, the size kept
                f.write(text[:at] + '"seed": 3' + text[at + 9:])
            for check in (alm.verify_run, alm.load_run):
                with self.assertRaises(alm.DamagedRun) as e:
                    check(out)
                self.assertIn(out + ": summary.json: changed (its SHA-256 is not the manifest's)", str(e.exception))
            self.assertTrue(issubclass(alm.DamagedRun, ValueError))
            self.assertEqual(alm.load_run(out, verify=False).summary["seed"], 3)  # read as it is, when asked
            os.remove(os.path.join(out, "trials.csv"))
            with self.assertRaises(alm.DamagedRun) as e:
                alm.verify_run(out)
            self.assertIn("trials.csv: missing", str(e.exception))
            binary = os.environ.get("ALM_BINARY")
            if binary:
                r = subprocess.run([binary, "plot", out], capture_output=True, text=True)
                self.assertEqual(r.returncode, 1, r.stderr)
                self.assertIn("error: " + out + ": trials.csv: missing; summary.json: changed", r.stderr)
                self.assertFalse(os.path.exists(os.path.join(out, "figures")))  # nothing drawn
            os.remove(os.path.join(out, "manifest.json"))  # a run made before manifests
            self.assertEqual(alm.verify_run(out), "no manifest")
            # unverified, a file that does not parse is named with its line
            with open(os.path.join(out, "trials.csv"), "w") as f:
                f.write("trial,samples,end\n1,2,3\n4,5\n")
            with self.assertRaises(ValueError) as e:
                alm.load_run(out)
            self.assertIn(os.path.join(out, "trials.csv") + ": Some errors were detected ! Line #3 (got 2 columns instead of 3)", str(e.exception))
            with open(path, "a") as f:
                f.write("}")
            with self.assertRaises(ValueError) as e:
                alm.load_run(out)
            self.assertRegex(str(e.exception), re.escape(path) + r":\d+: not readable JSON \(Extra data, column 1\)")
            if binary:
                r = subprocess.run([binary, "plot", out], capture_output=True, text=True)
                self.assertEqual(r.returncode, 1, r.stderr)
                self.assertRegex(r.stderr, "error: " + re.escape(path) + r":\d+: not readable JSON")
            with self.assertRaises(FileNotFoundError):
                alm.verify_run(os.path.join(d, "missing"))


if __name__ == "__main__":
    unittest.main()
