"""The 1-D kernel of each Runge-Kutta pair: a first run compiles the pair it uses only."""

import os
import subprocess
import sys

_FIRST_RUN = """
import cabiso
from cabiso.integrate import kernel, layout
cabiso.simulate(cabiso.Cabinet(), cabiso.HarmonicMotion(1.0, 1.0, 1.0), method="dp5")
print(len(kernel.INTEGRATE[layout.DP5].signatures), len(kernel.INTEGRATE[layout.BS3].signatures),
      len(kernel.dormand_prince_step.signatures), len(kernel.bogacki_shampine_step.signatures))
"""


def test_a_first_dp5_run_compiles_no_bs3_code(tmp_path):
    # a process of its own with an empty numba cache, so that it compiles
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", _FIRST_RUN], env=env, check=True,
                         capture_output=True, text=True).stdout.split()
    assert out == ["1", "0", "1", "0"]

