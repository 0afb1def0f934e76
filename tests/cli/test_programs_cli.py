"""The `gnnav` dispatcher and its programs (cli/command_table.h): the help lists every command,
each command reaches the program that runs it, and the robot-side program never loads the
trainer's libraries."""
import os
import re
import shutil
import subprocess
import unittest

from cli_support import BIN, run

PROGRAMS = os.path.dirname(BIN)


class Dispatcher(unittest.TestCase):
    def test_help_lists_every_command(self):
        r = run("--help")
        self.assertEqual(r.returncode, 0, r.stderr)
        for c in ["graph", "train", "embeddings", "model", "goal", "plan", "search", "serve", "eval", "pipeline"]:
            self.assertIn(f"\n  {c} ", r.stdout)
        # The version is CMakeLists.txt's project(gnnav VERSION ...), written nowhere else.
        with open(os.path.join(os.environ["GNNAV_SOURCE_DIR"], "CMakeLists.txt"), encoding="utf-8") as f:
            cmake = f.read()
        version = re.search(r"project\(gnnav VERSION ([0-9.]+)", cmake).group(1)
        self.assertEqual(run("--version").stdout.strip(), f"gnnav {version}")

    def test_unknown_and_missing_commands_are_errors(self):
        r = run("bogus")
        self.assertEqual(r.returncode, 1)
        self.assertIn('unknown command "bogus"', r.stderr)
        r = run()
        self.assertEqual(r.returncode, 1)
        self.assertIn("Commands:", r.stderr)

    def test_each_command_reaches_its_program(self):
        self.assertIn("--templates", run("goal", "train", "--help").stdout)    # gnnav-learn
        self.assertIn("--file", run("goal", "--help").stdout)                  # gnnav-sim
        self.assertIn("--ai2thor-aliases", run("serve", "--help").stdout)      # gnnav-robot
        self.assertIn("--counts", run("graph", "--help").stdout)               # gnnav-data
        self.assertIn("linkpred-thor", run("eval", "--help").stdout)           # gnnav-eval
        self.assertIn("--config", run("pipeline", "--help").stdout)            # gnnav-pipeline
        r = run("train", "--graph", "g", "--out", "m", "--bogus-option")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--bogus-option", r.stderr)

    def test_the_robot_program_never_loads_the_trainer(self):
        if shutil.which("ldd") is None:
            self.skipTest("no ldd")
        def libraries(program):
            out = subprocess.run(["ldd", os.path.join(PROGRAMS, program)], capture_output=True, text=True, check=True).stdout
            return [line.split()[0] for line in out.splitlines() if line.strip()]
        for program in ["gnnav-robot", "gnnav-sim"]:
            for lib in libraries(program):
                # Ceres is linked statically; its logging (glog, gflags) and CHOLMOD are the trainer's shared libraries.
                # (yaml-cpp is the robot's too: the ROS map reader uses it, as map_server does.)
                for heavy in ["libglog", "libgflags", "libcholmod", "libspqr", "liburdfdom"]:
                    self.assertFalse(lib.startswith(heavy), f"{program} loads {lib}")
        self.assertTrue(any(l.startswith("libglog") for l in libraries("gnnav-learn")))  # the check can fail
        self.assertLessEqual(len(libraries("gnnav")), 10)  # the dispatcher: the C and C++ runtimes only
        self.assertLessEqual(len(libraries("gnnav-data")), 20)

    def test_each_program_holds_only_the_parts_it_uses(self):
        # The parts are namespaces as well as libraries (gnnav::sim in sim/, ...): a program's
        # symbols say which parts' code it carries.
        if shutil.which("nm") is None:
            self.skipTest("no nm")
        def parts(program):
            out = subprocess.run(["nm", "-C", os.path.join(PROGRAMS, program)], capture_output=True, text=True, check=True).stdout
            return set(re.findall(r"\bgnnav::(eval|sim|train|scoring|dataset|serve|pipeline)::", out))
        never = {
            "gnnav-robot": {"eval", "sim", "train", "scoring", "dataset", "pipeline"},  # the runtime and serve only
            "gnnav-sim": {"train", "scoring", "serve", "pipeline"},
            "gnnav-eval": {"train", "serve", "pipeline"},  # evaluation scores with scoring/, never the trainer
            "gnnav-data": {"eval", "sim", "train", "scoring", "serve", "pipeline"},
            # It reads the reports' schemas only (eval_reports, train_report): no simulator.
            "gnnav-pipeline": {"sim", "scoring", "serve"},
        }
        for program, forbidden in never.items():
            self.assertEqual(parts(program) & forbidden, set(), f"{program} carries code it does not use")
        # The check can fail: these parts are in the programs that use them.
        self.assertIn("serve", parts("gnnav-robot"))
        self.assertIn("sim", parts("gnnav-sim"))
        self.assertLessEqual({"eval", "sim", "scoring"}, parts("gnnav-eval"))
        self.assertIn("train", parts("gnnav-learn"))

if __name__ == "__main__":
    unittest.main()
