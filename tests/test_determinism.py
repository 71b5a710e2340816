"""Models are the same from one Python process to the next, whatever the hash seed.

Sets of SymPy symbols iterate in an order that depends on ``PYTHONHASHSEED``; a model whose
choices (pivots of the loop constraints, reference values of the IGM) followed such an order
would differ from run to run.  Users diff generated code: it must be reproducible.
"""

import hashlib
import os
import subprocess
import sys

CODE = """
import symoro as sm
from symoro.dynamics.closed_loop import closed_loop_ddm
print(sm.kinematic_constraints(sm.robots.load("akr3000")).to_text())
print(sm.igm(sm.robots.load("rx90")).to_text())
print(closed_loop_ddm(sm.robots.load("sr400")).to_text())
"""


def test_models_do_not_depend_on_the_hash_seed():
    digests = set()
    for seed in ("1", "2"):
        out = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True,
                             check=True, env={**os.environ, "PYTHONHASHSEED": seed}).stdout
        assert "akr3000" in out.lower() or "AKR" in out
        digests.add(hashlib.sha256(out.encode()).hexdigest())
    assert len(digests) == 1
