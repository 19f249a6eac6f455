"""Load a problem from files: ``domain.pddl``, ``stream.pddl`` and ``problem.py``.

``problem.py`` defines at module level ``init`` (fact tuples), ``goal`` (a fact
or a formula of tuples) and ``streams`` (a dict from every declared stream,
function and predicate name to a Python callable). Optional: ``objects``, a
dict from symbol to type name for typed domains, and ``problems``, a dict
from a problem name to a dict with its own ``init``, ``goal`` (and
``objects``), or a function returning such a dict (so that heavy setup runs only
for the problem chosen), picked with ``tamp solve DIR --problem NAME``. Optional
hooks: ``check(plan) -> list[str]`` (replay a plan, return the problems found),
``render(plan, path)`` (draw it) and ``statistics() -> dict``. Instead of a
module-level problem, ``default = "NAME"`` names the entry of ``problems`` to use
when none is chosen.
"""
from __future__ import annotations

import ast
import difflib
import importlib.util
import random
import runpy
import sys
import threading
import traceback
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path
from types import ModuleType
from typing import Any, Iterator

from tamp.errors import DataLocation, ProblemDefinitionError, SourceLocation, TampError, exception_text
from tamp.pddl import parse_domain
from tamp.pddl.stream_parser import parse_streams
from tamp.problem import TampProblem, empty_spec, make_problem


#: loads and solves started from several threads run one after the other, each seeded afresh:
#: user code shares Python's and NumPy's global generators, so this keeps "same seed, same plan"
#: however the threads are scheduled (a lock, not state: nothing is kept between solves)
SOLVES = threading.RLock()


def seed_everything(seed: int | None) -> None:
    """Seed Python's ``random`` and NumPy's global generator (the samplers' usual sources)."""
    if seed is None:
        return
    random.seed(seed)
    try:
        import numpy as np
    except ImportError:  # pragma: no cover
        return
    np.random.seed(seed % (2 ** 32))


def read_text(path: Path, what: str) -> str:
    try:
        text = path.read_text(encoding="utf-8")
        return text[1:] if text.startswith("\ufeff") else text  # a byte-order mark is not PDDL
    except FileNotFoundError:
        raise TampError(f"{what} not found: {path}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise TampError(f"cannot read {what} {path}: {exc}") from None


@contextmanager
def own_folder_importable(folder: Path) -> Iterator[None]:
    """While problem.py runs, ``import helpers`` finds ``helpers.py`` beside it. The modules it
    imported from its folder are then dropped from ``sys.modules`` (problem.py keeps its own
    references), so two domains with a helper of the same name do not see each other's."""
    entry = str(folder)
    before = set(sys.modules)
    sys.path.insert(0, entry)
    try:
        yield
    finally:
        if entry in sys.path:
            sys.path.remove(entry)
        for name in set(sys.modules) - before:
            file = getattr(sys.modules[name], "__file__", None)
            if file and Path(file).resolve().is_relative_to(folder):
                del sys.modules[name]


def import_problem(path: str | Path, beside: str | Path | None = None) -> ModuleType:
    """Another problem.py (or any Python file) as a module, to build on its functions: a
    problem.py passes its own ``__file__`` as ``beside`` and a path relative to its folder, e.g.
    ``kitchen = tamp.import_problem("../../domains/panda_kitchen/problem.py", __file__)``. The
    file's own folder is importable while it runs (as for a problem.py that tamp loads)."""
    target = Path(path)
    if not target.is_absolute() and beside is not None:
        target = Path(beside).resolve().parent / target
    target = target.resolve()
    if not target.is_file():
        raise TampError(f"cannot import {path}: no such file ({target})", expected="the path of a .py file")
    spec = importlib.util.spec_from_file_location(f"tamp_imported_{target.stem}_{abs(hash(str(target)))}", target)
    if spec is None or spec.loader is None:
        raise TampError(f"cannot import {target}: not a Python file", expected="the path of a .py file")
    module = importlib.util.module_from_spec(spec)
    with own_folder_importable(target.parent):
        sys.modules[spec.name] = module  # as an import does: its dataclasses look their module up
        spec.loader.exec_module(module)
    return module


def run_problem_module(path: Path) -> dict[str, Any]:
    """Execute problem.py in a fresh namespace; errors in it point at its own lines."""
    try:
        with own_folder_importable(path.parent.resolve()):
            return runpy.run_path(str(path), run_name="__tamp_problem__")
    except SyntaxError as exc:
        raise ProblemDefinitionError(f"syntax error: {exc.msg}", SourceLocation(
            str(exc.filename), exc.lineno or 1, exc.offset or 1, exc.text or "")) from None
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # sys.exit() or any BaseException in problem.py is its error, not tamp's end
        raise _raised(exc, path, "loading the problem") from None


def _raised(exc: BaseException, path: Path, doing: str) -> ProblemDefinitionError:
    """The error for ``exc``, raised while ``doing`` (from the problem file ``path``): at the
    file's last line in the traceback, with tamp's own message (not its formatted text) for a
    :class:`TampError` raised by the streams' library."""
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if Path(f.filename).resolve() == path.resolve()]
    where = (SourceLocation(str(path), frames[-1].lineno or 1, 1, frames[-1].line or "") if frames
             else DataLocation(str(path)))
    return ProblemDefinitionError(f"{doing} raised {exception_text(exc)}", where)


def load(directory: str | Path | None = None, *, domain: str | Path | None = None,
         stream: str | Path | None = None, problem: str | Path | None = None,
         name: str | None = None, seed: int | None = None, strict_pddl: bool = False) -> TampProblem:
    """Load a TAMP problem from ``directory`` (or from explicit file paths).

    ``seed`` seeds ``random`` and NumPy before problem.py runs. ``name`` picks
    an entry of problem.py's ``problems`` dict. What PDDLStream accepts leniently is accepted
    with a warning (``problem.warnings``); ``strict_pddl`` makes each such leniency an error.
    """
    folder = Path(directory) if directory is not None else None
    problem_path = Path(problem) if problem else (folder / "problem.py" if folder else None)
    named = named_files(problem_path) if problem_path is not None and not domain \
        and not (folder is not None and (folder / "domain.pddl").is_file()) else {}
    domain_path = Path(domain) if domain else named.get("domain", folder / "domain.pddl" if folder else None)
    stream_path = Path(stream) if stream else named.get("stream", folder / "stream.pddl" if folder else None)
    if "stream" in named and not named["stream"].exists():
        raise TampError(f"stream file not found: {named['stream']} (STREAM_PDDL in {problem_path})")
    if domain_path is None or problem_path is None:
        raise TampError("need a folder, or the domain and problem.py paths")
    if folder is not None and not folder.is_dir():
        raise TampError(f"not a directory: {folder}")
    d = parse_domain(read_text(domain_path, "domain file"), str(domain_path), strict=strict_pddl)
    if stream_path is not None and stream_path.exists():
        spec = parse_streams(read_text(stream_path, "stream file"), d, str(stream_path), strict=strict_pddl)
        d = spec.extend(d)
    elif stream:
        raise TampError(f"stream file not found: {stream_path}")
    else:
        spec = empty_spec()
    if not problem_path.is_file():
        raise TampError(f"problem file not found: {problem_path}")
    with SOLVES:
        return _load_module(domain_path, problem_path, d, spec, name, seed, strict_pddl)


def _load_module(domain_path: Path, problem_path: Path, d: Any, spec: Any, name: str | None, seed: int | None,
                 strict_pddl: bool) -> TampProblem:
    seed_everything(seed)
    module = run_problem_module(problem_path.resolve())
    source = str(problem_path)
    chosen: dict[str, Any] = module
    if name is None and "init" not in module and isinstance(module.get("default"), str):
        name = module["default"]  # no module-level problem: the named default of `problems`
    if name is not None:
        problems = module.get("problems")
        if not isinstance(problems, dict) or name not in problems:
            known = ", ".join(problems) if isinstance(problems, dict) else "(problem.py defines no 'problems' dict)"
            near = difflib.get_close_matches(name, list(problems), n=1) if isinstance(problems, dict) else []
            hint = f"; did you mean '{near[0]}'?" if near else ""
            raise ProblemDefinitionError.at(DataLocation(source), f"no problem named '{name}'{hint}", expected=f"one of {known}")
        entry = problems[name]
        if callable(entry):  # a function building the problem: heavy setup runs only when chosen
            try:
                entry = entry()
            except KeyboardInterrupt:
                raise
            except BaseException as exc:
                raise _raised(exc, problem_path, f"building problem '{name}'") from None
        if not isinstance(entry, dict):
            raise ProblemDefinitionError.at(DataLocation(source, f"problem '{name}'"), f"it is a {type(entry).__name__}",
                                         expected="a dict with init, goal (and streams, objects), or a function "
                                                  "returning one")
        chosen = {**module, **entry}
    missing = [k for k in ("init", "goal", "streams") if k not in chosen]
    if missing:
        raise ProblemDefinitionError.at(DataLocation(source), f"problem.py must define {', '.join(missing)} at module level",
                                     expected="init = [...], goal = (...), streams = {...} (or problems = {...} and default = \"NAME\")")
    problem = make_problem(d, spec, chosen["init"], chosen["goal"], chosen["streams"], chosen.get("objects", {}),
                           name or problem_path.parent.name, source, strict=strict_pddl,
                           label=f"problem '{name}'" if name is not None else "")
    hooks = {k: chosen[k] for k in HOOKS if callable(chosen.get(k))}
    return replace(problem, hooks=hooks) if hooks else problem


HOOKS = ("check", "render", "statistics", "plan_statistics", "scene")


def list_problems(problem: str | Path) -> list[tuple[str, str]]:
    """The problems a problem.py defines, as (name, first line of its docstring): the entries of
    its ``problems`` dict, or ("", module docstring) for a module-level problem only."""
    path = Path(problem)
    if not path.is_file():
        raise TampError(f"problem file not found: {path}")
    module = run_problem_module(path.resolve())
    problems = module.get("problems")
    out = []
    if isinstance(problems, dict):
        for name, entry in problems.items():
            doc = getattr(entry, "__doc__", None) if callable(entry) else (entry.get("doc") if isinstance(entry, dict) else None)
            if callable(entry) and getattr(entry, "__name__", "") == "<lambda>":
                doc = None
            out.append((str(name), (doc or "").strip().splitlines()[0] if doc and doc.strip() else ""))
    if "init" in module or not out:
        doc = (module.get("__doc__") or "").strip()
        out.insert(0, ("", doc.splitlines()[0] if doc else ""))
    return out


def named_files(problem: Path) -> dict[str, Path]:
    """The domain and stream files a problem.py names for itself, read without running it: the
    string constants ``DOMAIN_PDDL`` and ``STREAM_PDDL`` at its top level, paths relative to its
    folder (``DOMAIN_PDDL = "../../domains/panda_kitchen/domain.pddl"``). A problem written for
    another folder's domain is then solved as ``tamp solve FOLDER``. Empty if it names none."""
    try:
        tree = ast.parse(problem.read_text(), str(problem))
    except (OSError, SyntaxError, UnicodeDecodeError, ValueError):
        return {}  # running it reports what is wrong
    found: dict[str, Path] = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name) \
                and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str):
            role = {"DOMAIN_PDDL": "domain", "STREAM_PDDL": "stream"}.get(node.targets[0].id)
            if role is not None:
                found[role] = problem.parent / node.value.value
    return found


def companion_files(problem: Path) -> dict[str, Path]:
    """The domain (and stream) files that go with a problem.py: the ``domain.pddl`` beside it and
    the ``stream.pddl`` if there is one, or, with no ``domain.pddl`` there, those it names
    (:func:`named_files`)."""
    folder = problem.parent
    own = {"domain": folder / "domain.pddl"}
    if (folder / "stream.pddl").is_file():
        own["stream"] = folder / "stream.pddl"
    return own if own["domain"].is_file() else {**own, **named_files(problem)}


@dataclass(frozen=True)
class Source:
    """Where a benchmarked domain's files are: usually one folder, or a problem.py folder solved
    with domain and stream files kept elsewhere (another project's, read unchanged)."""

    folder: Path
    domain: Path
    stream: Path | None

    @staticmethod
    def of(folder: Path, domain: Path | None = None, stream: Path | None = None) -> "Source":
        files = companion_files(folder / "problem.py")
        return Source(folder, domain or files["domain"], stream or files.get("stream"))

    @property
    def label(self) -> str:
        """The folder's name, and the domain file's when it is not the folder's own domain.pddl."""
        own = self.domain.resolve() == (self.folder / "domain.pddl").resolve()
        if own:
            return self.folder.name
        where = self.domain.stem if self.domain.stem != "domain" else \
            f"{self.domain.parent.parent.name}/{self.domain.parent.name}"
        return f"{self.folder.name}[{where}]"

    @property
    def problem(self) -> Path:
        return self.folder / "problem.py"

    def files(self) -> list[str]:
        return [str(self.domain)] + ([str(self.stream)] if self.stream else []) + [str(self.problem)]


def problem_names(source: "Source | Path") -> list[str | None]:
    """The named problems of a domain folder's problem.py, or [None] for its only problem."""
    folder = source.folder if isinstance(source, Source) else source
    module = run_problem_module((folder / "problem.py").resolve())
    problems = module.get("problems")
    return list(problems) if isinstance(problems, dict) else [None]
