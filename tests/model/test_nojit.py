"""The kernel's fast tests again in pure Python (NUMBA_DISABLE_JIT=1): the jitted code and
the Python it is compiled from must mean the same thing."""
import os
import re
import subprocess
import sys

import pytest


@pytest.mark.kernel
def test_kernel_tests_pass_without_jit(repo_root):
    env = dict(os.environ, NUMBA_DISABLE_JIT="1", QT_QPA_PLATFORM="offscreen")
    proc = subprocess.run(
        [sys.executable, "tests/support/without_qgis.py", "--import-mode=importlib", "-q",
         "-p", "no:cacheprovider", "-W", "ignore:overflow encountered:RuntimeWarning",
         "-m", "nojit", "tests/model/test_kernel_physics.py",
         "tests/model/test_fragmentation.py", "tests/model/test_raster_merge.py"],
        cwd=repo_root, env=env, capture_output=True, text=True, timeout=900)
    tail = proc.stdout[-3000:] + proc.stderr[-2000:]
    assert proc.returncode == 0, tail
    passed = re.search(r"(\d+) passed", proc.stdout)
    assert passed and int(passed.group(1)) >= 10, tail
