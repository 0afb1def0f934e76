"""The `gnnav` dispatcher and its programs (cli/command_table.h): the help lists every command,
each command reaches the program that runs it, and the robot-side program never loads the
trainer's libraries."""
import os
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
        self.assertEqual(run("--version").stdout.strip(), "gnnav 0.1.0")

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

    def test_the_robot_program_holds_no_simulator(self):
        if shutil.which("nm") is None:
            self.skipTest("no nm")
        def eval_symbols(program):
            out = subprocess.run(["nm", "-C", os.path.join(PROGRAMS, program)], capture_output=True, text=True, check=True).stdout
            return [line for line in out.splitlines() if "gnnav::eval::" in line]
        self.assertEqual(eval_symbols("gnnav-robot"), [], "gnnav-robot links the simulator (gnnav::eval)")
        self.assertTrue(eval_symbols("gnnav-sim"))  # the check can fail


if __name__ == "__main__":
    unittest.main()
