"""docs/python.md's example runs as written: its ```python blocks, in order, in one namespace,
from the repository's root (the paths in it are relative to it)."""
import os
import re

from conftest import SOURCE_DIR

DOC = os.path.join(SOURCE_DIR, "docs", "python.md")


def test_docs_python_example_runs(monkeypatch, tmp_path):
    with open(DOC) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), flags=re.S)
    assert len(blocks) >= 4, "docs/python.md lost its example"
    monkeypatch.chdir(SOURCE_DIR)
    monkeypatch.setenv("TMPDIR", str(tmp_path))  # the example's temporary folders go here
    import tempfile
    tempfile.tempdir = None  # re-read TMPDIR
    namespace = {"__name__": "docs_python_example"}
    for i, block in enumerate(blocks):
        exec(compile(block, "%s, block %d" % (DOC, i + 1), "exec"), namespace)
    assert not [p for p in os.listdir(SOURCE_DIR) if p.startswith(("calib_", "result"))]
