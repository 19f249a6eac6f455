"""The README's tutorial, typed in as written, solves."""
from __future__ import annotations

import re
from pathlib import Path

from tamp.api import solve
from tamp.loading import load
from tamp.status import Status

README = Path(__file__).resolve().parent.parent / "README.md"


def test_tutorial_solves(tmp_path: Path) -> None:
    text = README.read_text()
    tutorial = text[text.index("## Write your own domain"):text.index("## The problem.py contract")]
    lisp = re.findall(r"```lisp\n(.*?)```", tutorial, re.S)
    python = re.findall(r"```python\n(.*?)```", tutorial, re.S)
    assert len(lisp) == 2 and len(python) == 1
    (tmp_path / "domain.pddl").write_text(lisp[0])
    (tmp_path / "stream.pddl").write_text(lisp[1])
    (tmp_path / "problem.py").write_text(python[0])
    s = solve(load(tmp_path, seed=0), max_time=60)
    assert s.status is Status.SOLVED
    picks = [st.args[0] for st in s.plan if st.action == "pick"]
    assert "b" in picks and picks[-1] == "a"
    final_a = [st.args[1] for st in s.plan if st.action == "place" and st.args[0] == "a"][-1]
    assert 6.0 <= final_a[0] <= 8.0  # inside red with its width


def test_layout_names_every_module_and_only_modules_that_exist() -> None:
    text = README.read_text()
    layout = text[text.index("## Layout"):]
    root = README.parent
    named = set(re.findall(r"`([a-z_]+\.py)`", layout))
    modules = {p.name for folder in ("tamp", "planners", "streams") for p in (root / folder).rglob("*.py")
               if p.name != "__init__.py" and p.name != "__main__.py" and "bench" not in p.parts}
    examples = {p.name for p in (root / "examples").glob("*.py")}
    assert modules - named == set(), "modules the Layout does not describe"
    assert named - modules - examples - {"problem.py"} == set(), "the Layout names modules that do not exist"
