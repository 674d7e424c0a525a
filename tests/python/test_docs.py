# SPDX-License-Identifier: GPL-3.0-or-later
# docs/python.md's examples run as written: every ```python block, in order,
# in a folder where _data/meshes holds the sample meshes.
import os
import re

import pytest

from conftest import SOURCE


def test_the_examples_of_docs_python_md_run(data_dir, tmp_path, monkeypatch):
    text = open(os.path.join(SOURCE, "docs", "python.md"), encoding="utf-8").read()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 3
    (tmp_path / "_data").mkdir()
    os.symlink(data_dir, tmp_path / "_data" / "meshes")
    monkeypatch.chdir(tmp_path)
    scope = {"__name__": "__main__"}
    for block in blocks:
        exec(compile(block, "docs/python.md", "exec"), scope)
    assert os.path.getsize("dino-labels.txt") > 0
