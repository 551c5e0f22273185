"""docs/python.md's worked example, run as written there."""
import os
import re

import pytest

from conftest import source_dir


def blocks():
    with open(os.path.join(source_dir(), "docs", "python.md"), encoding="utf-8") as f:
        return re.findall(r"```python\n(.*?)```", f.read(), re.S)


def test_the_docs_example_runs(tmp_path, monkeypatch, capsys):
    optimize, plot = blocks()
    monkeypatch.chdir(tmp_path)
    scope = {}
    exec(compile(optimize, "docs/python.md (optimize)", "exec"), scope)
    printed = capsys.readouterr().out
    assert printed.startswith("solved amplitude")
    assert re.search(r"smallest 2-D margin \+\d+\.\d\d mm", printed)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        pytest.skip("matplotlib is missing (Debian python3-matplotlib): the plot is not made")
    exec(compile(plot, "docs/python.md (plot)", "exec"), scope)
    png = tmp_path / "margins.png"
    assert png.stat().st_size > 1000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
