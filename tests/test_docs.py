"""The algorithm reference in docs/ is generated from the algorithms: it must be current."""
import subprocess
import sys


def test_algorithm_reference_is_current(repo_root, tmp_path):
    out = tmp_path / "algorithms.md"
    proc = subprocess.run([sys.executable, str(repo_root / "docs" / "make_algorithm_docs.py"),
                           str(out)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    committed = (repo_root / "docs" / "algorithms.md").read_text(encoding="utf-8")
    assert out.read_text(encoding="utf-8") == committed, (
        "docs/algorithms.md is out of date: run docs/make_algorithm_docs.py")
    for alg in ("simulaterockfall", "densitypolygons", "depositstatistics", "fitpowerlaw"):
        assert f'<a id="{alg}"></a>' in committed
