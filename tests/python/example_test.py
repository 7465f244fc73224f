"""examples/python/random_rollout.py runs as its docstring says."""
import os
import subprocess
import sys

from conftest import ROOT


def test_random_rollout_example_runs(scenario):
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / "random_rollout.py"), str(scenario), "1"],
                         check=True, capture_output=True, text=True, env=dict(os.environ), timeout=300)
    assert "episode 0: return" in out.stdout and "VecEnv: 8 episodes" in out.stdout
