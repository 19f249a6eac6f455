"""The ``tamp`` command line: ``tamp solve``.

Exit codes: 0 solved, 1 unsolvable, 2 bad input, 3 out of budget,
130 interrupted, 70 internal error. Results go to stdout; messages, progress
and errors to stderr.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import logging
import math
import os
import re
import sys
import traceback
from pathlib import Path
from typing import Any, Sequence

from tamp.errors import Location, TampError
from tamp.output_paths import check_output_path
from tamp.planners import DEFAULT_HEURISTIC, DEFAULT_SEARCH, HEURISTICS, SEARCHES
from tamp.settings import ALGORITHMS, ISOLATION_MODES, Settings
from tamp.status import EXIT_INTERNAL_ERROR, Status
from tamp.watchdog import hard_deadline, second_interrupt_exits

PROJECT = Path(__file__).resolve().parent.parent


def project_defaults() -> dict[str, str]:
    """The project's ``[tool.tamp]`` table in pyproject.toml: the bundled default problem and picture."""
    import tomllib

    try:
        table = tomllib.loads((PROJECT / "pyproject.toml").read_text()).get("tool", {}).get("tamp", {})
    except (OSError, tomllib.TOMLDecodeError):
        table = {}
    return {"default-problem": str(PROJECT / table.get("default-problem", "domains/panda_kitchen")),
            "default-picture": table.get("default-picture", "tamp-plan.gif")}


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
    if math.isnan(value) or value < 0:
        raise argparse.ArgumentTypeError(f"expected a number >= 0, got '{text}'")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="tamp", description="Task and motion planning with PDDL and streams.")
    sub = parser.add_subparsers(dest="command", required=True)
    solve = sub.add_parser("solve", help="solve a problem and print the plan",
                           description="Solve a TAMP problem (DIR with domain.pddl, stream.pddl and problem.py, "
                                       "or those files) or a classical one (DIR with domain.pddl and problem.pddl, "
                                       "or DOMAIN.pddl PROBLEM.pddl). With no files, the bundled default problem.")
    solve.add_argument("files", nargs="*", help="DIR, or the files (.pddl and problem.py) in any order")
    solve.add_argument("--algorithm", default=None, choices=ALGORITHMS,
                       help=f"TAMP algorithm (default {Settings().algorithm})")
    solve.add_argument("--problem", default=None, help="a problem named in problem.py's 'problems' dict")
    solve.add_argument("--seed", type=int, default=0,
                       help="seed random and numpy before problem.py is loaded (default 0: runs repeat exactly)")
    solve.add_argument("--max-iterations", type=positive_float, default=math.inf, help="TAMP iteration budget")
    solve.add_argument("--max-stream-calls", type=positive_float, default=math.inf, help="stream call budget")
    solve.add_argument("--stream-timeout", type=positive_float, default=math.inf,
                       help="seconds one stream call may take before it is stopped (a failed sample)")
    solve.add_argument("--isolation", default="auto", choices=ISOLATION_MODES,
                       help="where stream calls run: auto (in this process; a stream that ignores an interruption "
                            "moves to a worker process), process (all in a worker process, killed at a call's "
                            "limit), none (default auto)")
    solve.add_argument("--max-facts", type=positive_float, default=math.inf, help="budget on known facts")
    solve.add_argument("--max-instances", type=positive_float, default=math.inf, help="budget on stream instances")
    solve.add_argument("--strict", action="store_true", help="a stream that raises stops the solve with an error")
    solve.add_argument("--strict-pddl", action="store_true",
                       help="what PDDLStream accepts leniently (each a warning) is an error")
    solve.add_argument("--search", default=DEFAULT_SEARCH, choices=sorted(SEARCHES), help="search algorithm")
    solve.add_argument("--heuristic", default=DEFAULT_HEURISTIC, choices=sorted(HEURISTICS), help="heuristic")
    solve.add_argument("--weight", type=positive_float, default=None, help="heuristic weight w (inf for greedy)")
    solve.add_argument("--improve", type=positive_float, default=Settings().improve,
                       help="TAMP: states a weighted A* (w=2) may expand for a cheaper plan over the real "
                            "values once one is found, at most 20x the first search's (0: keep the first; "
                            "default %(default)g)")
    solve.add_argument("--max-time", type=positive_float, default=math.inf, help="time budget in seconds")
    solve.add_argument("--max-expansions", type=positive_float, default=math.inf, help="expansion budget")
    solve.add_argument("--json", action="store_true", help="print exactly one JSON object on stdout")
    solve.add_argument("--no-validate", action="store_true",
                       help="skip the independent plan validation (and the domain's replay check)")
    solve.add_argument("--output", type=Path, default=None, help="also write the JSON document to this file")
    solve.add_argument("--render", type=Path, default=None,
                       help="draw the plan to this file with the domain's render function (the Panda's: .gif motion, .png storyboard, .html 3D viewer)")
    solve.add_argument("-v", "--verbose", action="count", default=0, help="more messages on stderr")
    solve.add_argument("-q", "--quiet", action="store_true", help="only errors on stderr")
    bench = sub.add_parser("bench", help="problems x algorithms x seeds -> a table",
                           description="Solve each problem of the given domain folders with each algorithm and "
                                       "seed, in this process, and print a table of solve rate, times, stream "
                                       "calls, searches and costs.")
    check = sub.add_parser("check", help="parse and validate the files without solving; report every error",
                           description="Parse and validate a domain, stream file and problem (DIR or the files) "
                                       "without solving. Every error is reported with file:line:col; the exit code "
                                       "is 2 if there is any.")
    check.add_argument("files", nargs="*", help="DIR, or the files (.pddl and problem.py) in any order; "
                                                "a lone domain, or a domain and a stream file, will do")
    check.add_argument("--strict-pddl", action="store_true",
                       help="what PDDLStream accepts leniently (each a warning) is an error")
    check.add_argument("--problem", default=None, help="check only this problem of problem.py (default: every one)")
    for command in (solve, check):
        command.add_argument("--domain", type=Path, default=None,
                             help="use this domain.pddl (e.g. another project's, unchanged) instead of the folder's")
        command.add_argument("--stream", type=Path, default=None,
                             help="use this stream.pddl instead of the folder's")
    problems = sub.add_parser("problems", help="list the problems of a problem.py with their descriptions",
                              description="List the problems a problem.py defines (its 'problems' dict), each with "
                                          "the first line of its docstring.")
    problems.add_argument("files", nargs="*", help="DIR, or a problem.py")
    check.add_argument("-v", "--verbose", action="count", default=0)
    check.add_argument("-q", "--quiet", action="store_true")
    bench.add_argument("folders", nargs="*", help="domain folders (default: every folder in domains/ with a problem.py)")
    bench.add_argument("--algorithms", default=",".join(ALGORITHMS), help="comma-separated algorithms")
    bench.add_argument("--seeds", type=int, default=10, help="number of seeds (FIRST..FIRST+N-1)")
    bench.add_argument("--first-seed", type=int, default=0, help="the first seed (default 0)")
    bench.add_argument("--domain", type=Path, default=None,
                       help="the domain.pddl to use for the folders given (default: each folder's own)")
    bench.add_argument("--stream", type=Path, default=None, help="the stream.pddl to use for the folders given (default: each folder's own)")
    bench.add_argument("--max-time", type=positive_float, default=60.0, help="time budget per solve")
    bench.add_argument("--problem", default=None, help="only the problem with this name")
    bench.add_argument("--csv", type=Path, default=None, help="also write every run to this CSV file")
    bench.add_argument("--process-seeds", type=int, default=0,
                       help="also time this many whole 'tamp solve' processes per row")
    bench.add_argument("-v", "--verbose", action="count", default=0)
    bench.add_argument("-q", "--quiet", action="store_true")
    add_batch_parser(sub)
    return parser


def add_batch_parser(sub: Any) -> None:
    batch = sub.add_parser("batch", help="many (problem, seed) solves in worker processes -> a JSON-lines file",
                           description="Solve every (problem, seed) of a domain, each in its own worker process "
                                       "(a crash or hang loses that run only), appending one JSON record per "
                                       "run to --out as it finishes. Run again with the same --out to resume: "
                                       "only the missing runs are made. --summary FILE prints a table of a file.")
    batch.add_argument("folder", nargs="?", help="the domain folder (domain.pddl, stream.pddl, problem.py)")
    batch.add_argument("--problem", action="append", default=None,
                       help="a problem of problem.py (repeat for several; default: every problem)")
    batch.add_argument("--seeds", default="1..10", help="A..B (inclusive), N (1..N) or a list 1,5,9")
    batch.add_argument("--algorithm", default=Settings().algorithm, choices=ALGORITHMS)
    batch.add_argument("--max-time", type=positive_float, default=60.0, help="time budget per solve (s)")
    batch.add_argument("--kill-after", type=positive_float, default=None,
                       help="seconds after which a worker is killed (default: 1.1 x max-time + 30)")
    batch.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="processes (or Ray CPUs) at a time")
    batch.add_argument("--out", type=Path, default=None, help="the JSON-lines file to append to")
    batch.add_argument("--ray", nargs="?", const="", default=None, metavar="ADDRESS",
                       help="run the jobs as Ray tasks (a local Ray when no address is given)")
    batch.add_argument("--domain", type=Path, default=None, help="a domain.pddl kept outside the folder")
    batch.add_argument("--stream", type=Path, default=None, help="a stream.pddl kept outside the folder")
    batch.add_argument("--summary", type=Path, default=None, metavar="FILE",
                       help="print the table of a batch file (solved per problem, median and p90 time, calls)")
    batch.add_argument("-v", "--verbose", action="count", default=0)
    batch.add_argument("-q", "--quiet", action="store_true")


def cmd_batch(args: argparse.Namespace) -> int:
    from tamp.batch import parse_seeds, run_batch, summary

    if args.summary is not None:
        print(summary(args.summary))
        return 0
    if args.folder is None or args.out is None:
        raise TampError("tamp batch needs a domain folder and --out FILE.jsonl (or --summary FILE)",
                        expected="tamp batch DIR --seeds 1..10 --out runs.jsonl")
    if not (Path(args.folder) / "problem.py").is_file():
        raise TampError(f"{args.folder} has no problem.py", found=args.folder,
                        expected="a domain folder with problem.py (and domain.pddl, stream.pddl, or --domain/--stream)")
    settings = Settings(algorithm=args.algorithm, max_time=args.max_time)
    report = run_batch(args.folder, args.out, problems=args.problem, seeds=parse_seeds(args.seeds),
                       settings=settings, workers=args.workers, use_ray=args.ray is not None,
                       ray_address=args.ray or None, kill_after=args.kill_after, domain=args.domain,
                       stream=args.stream, progress=not args.quiet,
                       log_level=logging.WARNING if args.verbose else logging.ERROR)
    counts = ", ".join(f"{k} {v}" for k, v in sorted(report.counts.items())) or "nothing to do"
    print(f"tamp batch: {report.ran} run(s) in {report.seconds:.1f}s ({counts}); "
          f"{report.skipped} already in {args.out}")
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    from tamp.bench.tamp_bench import Source, bench

    folders = [Path(f) for f in args.folders] or sorted(p.parent for p in (PROJECT / "domains").glob("*/problem.py"))
    sources = []
    for f in folders:
        if not (f / "problem.py").is_file():
            raise TampError(f"{f} has no problem.py", expected="a domain folder with domain.pddl, stream.pddl, problem.py")
        source = Source.of(f, args.domain, args.stream)
        for path in (source.domain, source.stream):
            if path is not None and not path.is_file():
                raise TampError(f"{path} not found", expected=f"{f}/domain.pddl, or --domain FILE (and --stream FILE)")
        sources.append(source)
    algorithms = [a.strip() for a in args.algorithms.split(",") if a.strip()]
    for a in algorithms:
        if a not in ALGORITHMS:
            raise TampError(f"unknown algorithm '{a}'", expected="one of " + ", ".join(ALGORITHMS))
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    if args.csv is not None:  # checked before the runs, not when they are done
        args.csv = args.csv.resolve()
        inputs = [p.resolve() for src in sources for p in (src.domain, src.stream, src.folder / "problem.py") if p]
        check_output_path(args.csv, inputs, "--csv")
    print(bench(sources, algorithms, seeds, args.max_time, args.csv, args.process_seeds, args.problem))
    return 0


def pddl_kind(path: Path) -> str:
    """'domain', 'problem' or 'stream', from the file's (define (KIND ...)) header."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise TampError(f"file not found: {path}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise TampError(f"cannot read {path}: {exc}") from None
    match = re.search(r"\(\s*define\s*\(\s*(domain|problem|stream)\b", text, re.IGNORECASE)
    if not match:
        raise TampError(f"{path}: not a PDDL domain, problem or stream file",
                        expected="(define (domain ...)), (define (problem ...)) or (define (stream ...))")
    return match.group(1).lower()


def resolve_files(files: Sequence[str], need_problem: bool = True, domain: str | Path | None = None,
                  stream: str | Path | None = None) -> dict[str, Path]:
    """The role of each input: domain, problem (PDDL), stream, python (problem.py).

    With ``need_problem`` False (``tamp check``), a lone domain or a domain and stream file will do.
    A problem.py's domain and stream files default to :func:`tamp.loading.companion_files`;
    ``domain`` and ``stream`` (``--domain``, ``--stream``) replace them (another project's files
    for a folder's problem.py, as ``tamp batch`` and ``tamp bench`` take them)."""
    given = {role: Path(f) for role, f in (("domain", domain), ("stream", stream)) if f is not None}
    for role, path in given.items():
        if not path.is_file():
            raise TampError(f"--{role} {path}: no such file", expected=f"a {role} .pddl file")
    if files or not given:
        roles = _file_roles(files, "domain" not in given)
    else:
        roles = {}
    for role, path in given.items():
        if role in roles and any(Path(f) == roles[role] for f in files):
            raise TampError(f"two {role} files: {roles[role]} and --{role} {path}")
    roles.update(given)
    if "domain" not in roles or (need_problem and not ({"problem", "python"} & set(roles))):
        raise TampError("need a domain and a problem", expected="DIR, or DOMAIN.pddl PROBLEM.pddl, "
                                                                 "or DOMAIN.pddl STREAM.pddl PROBLEM.py")
    return roles


def _file_roles(files: Sequence[str], need_domain: bool) -> dict[str, Path]:
    """The roles of the files given (see :func:`resolve_files`); ``need_domain``: a folder
    without problem.py must have its own domain.pddl."""
    from tamp.loading import companion_files

    if not files:
        files = [project_defaults()["default-problem"]]
    if len(files) == 1 and Path(files[0]).is_dir():
        folder = Path(files[0])
        if (folder / "problem.py").is_file():
            return {"python": folder / "problem.py", **companion_files(folder / "problem.py")}
        names = ("domain.pddl", "problem.pddl") if need_domain else ("problem.pddl",)
        missing = [n for n in names if not (folder / n).is_file()]
        if missing:
            raise TampError(f"{folder} has no problem.py, and no {' or '.join(missing)}",
                            expected="a folder with domain.pddl, stream.pddl and problem.py, "
                                     "or with domain.pddl and problem.pddl")
        found = {"problem": folder / "problem.pddl"}
        if (folder / "domain.pddl").is_file():
            found["domain"] = folder / "domain.pddl"
        return found
    roles: dict[str, Path] = {}
    for f in files:
        path = Path(f)
        if path.is_dir():
            raise TampError(f"{path} is a directory; give either one directory or files",
                            expected="DIR, or DOMAIN.pddl PROBLEM.pddl, or DOMAIN.pddl STREAM.pddl PROBLEM.py")
        role = "python" if path.suffix == ".py" else pddl_kind(path)
        if role in roles:
            raise TampError(f"two {role} files: {roles[role]} and {path}")
        roles[role] = path
    if "python" in roles and "domain" not in roles:
        roles = {**companion_files(roles["python"]), **roles}  # a stream file given is kept
    if "problem" in roles and "python" in roles:
        raise TampError("give either a PDDL problem or a problem.py, not both")
    return roles


def format_number(x: float | None) -> str:
    if x is None:
        return "null"
    return str(int(x)) if float(x).is_integer() else f"{x:g}"


def emit(result: Any, as_json: bool, out: Any = None, extra: dict[str, Any] | None = None) -> None:
    """The result on ``out`` (stdout): one JSON object (with ``extra``, e.g. the scene), or the
    plan and its cost."""
    out = out if out is not None else sys.stdout
    if as_json:
        print(json.dumps({**result.to_json(), **(extra or {})}), file=out, flush=True)
        return
    if result.plan is not None:
        for step in result.plan:
            print(step, file=out)
        print(f"; cost = {format_number(result.cost)}", file=out)


def unused_name(name: str) -> Path:
    """``name`` in the working directory, or ``stem-1.ext``, ``stem-2.ext``, ... if it exists."""
    path = Path(name)
    n = 1
    while path.exists():
        path = Path(f"{Path(name).stem}-{n}{Path(name).suffix}")
        n += 1
    return path


def guard_outputs(args: argparse.Namespace, roles: dict[str, Path]) -> None:
    """Never write over an input file (by path, or by another name of the same file: a hard link
    on the same device), into a directory, or where the user may not write. Output paths are made
    absolute now, so that a problem.py that changes the working directory cannot turn a relative
    --output into the path of an input; the check runs again after problem.py has run."""
    inputs = [p.resolve() for p in roles.values()]
    for attr in ("output", "render"):
        out = getattr(args, attr)
        if out is None:
            continue
        out = out.resolve()
        setattr(args, attr, out)
        check_output_path(out, inputs, "--" + attr)


def cmd_solve(args: argparse.Namespace) -> int:
    if args.json:  # the user's code may print: keep stdout for the one JSON object
        out = sys.stdout
        with contextlib.redirect_stdout(sys.stderr):
            return solve_command(args, out)
    return solve_command(args, sys.stdout)


def solve_command(args: argparse.Namespace, out: Any) -> int:
    default = not args.files
    roles = resolve_files(args.files, domain=args.domain, stream=args.stream)
    guard_outputs(args, roles)
    log = logging.getLogger("tamp")
    problem = None
    extra: dict[str, Any] = {}
    if "python" in roles:
        from tamp.api import solve
        from tamp.loading import load

        problem = load(domain=roles["domain"], stream=roles.get("stream"), problem=roles["python"],
                       name=args.problem, seed=args.seed, strict_pddl=args.strict_pddl)
        guard_outputs(args, roles)  # again: problem.py may have made a link to an input meanwhile
        from tamp.solution import to_jsonable

        extra["goal"] = to_jsonable(problem.goal)
        if "scene" in problem.hooks:  # the initial scene as data, before solving (a failing hook fails first)
            from tamp.api import call_hook

            extra["scene"] = to_jsonable(call_hook(problem, "scene"))
        if args.render is not None and "render" not in problem.hooks:  # say so before solving, not after
            raise TampError(f"--render: problem '{problem.name}' has no render(plan, path) function in its problem.py")
        for warning in problem.warnings:
            log.warning("%s", warning.format())
        settings = settings_from(args)

        def on_stop(status: Status, message: str) -> None:  # user code held the process past its budget
            print(f"tamp: {status.value}: {message}", file=sys.stderr, flush=True)
            if args.json:
                emit_failure(status, message, out=out)

        with hard_deadline(settings.max_time, on_stop), second_interrupt_exits(on_stop):
            result = solve(problem, settings)
    else:
        if args.render is not None:
            raise TampError("--render needs a TAMP problem (a problem.py with a render function)")
        from tamp.planning import plan_pddl

        result = plan_pddl(roles["domain"], roles["problem"], settings_from(args))
    if problem is not None and not args.no_validate:
        from tamp.api import replay_checked

        result = replay_checked(problem, result)
    emit(result, args.json, out, extra)
    try:  # after the result is out: a failure here is said on stderr, never as a second JSON object
        write_outputs(args, result, problem, default, log, extra)
    except (TampError, OSError) as err:
        text = err.format() if isinstance(err, TampError) else f"cannot write: {err}"
        print(f"tamp: {text}", file=sys.stderr)
        return Status.ERROR.exit_code
    if problem is not None and not args.quiet and "total_time" in result.stats:
        print(f"tamp: {time_summary(result.stats)}", file=sys.stderr)
    if result.status is not Status.SOLVED:
        log.warning("%s: %s", result.status.value, result.message)
    else:
        log.info("solved: %d steps, cost %s, %.3fs%s", len(result.plan), format_number(result.cost),
                 result.stats.get("total_time", 0), f" ({result.message})" if result.message else "")
    return result.status.exit_code


def settings_from(args: argparse.Namespace) -> Settings:
    """The one :class:`Settings` of a ``tamp solve`` command line (PDDL and TAMP alike)."""
    return Settings(algorithm=args.algorithm or Settings().algorithm, search=args.search,
                    heuristic=args.heuristic, weight=args.weight, max_time=args.max_time,
                    max_expansions=args.max_expansions, max_iterations=args.max_iterations,
                    max_stream_calls=args.max_stream_calls, strict=args.strict, seed=args.seed,
                    progress=not args.quiet, stream_timeout=args.stream_timeout, isolation=args.isolation,
                    max_facts=args.max_facts, max_instances=args.max_instances, validate=not args.no_validate,
                    improve=args.improve)


def time_summary(stats: dict[str, Any], most: int = 3) -> str:
    """One line: where the solve's time went, and the streams that took most of it."""
    parts = [f"{stats['total_time']:.2f} s"]
    for key, label in (("ground_time", "grounding"), ("search_time", "search"), ("closure_time", "closure"),
                       ("sample_time", "streams"), ("validate_time", "validation")):
        if stats.get(key):
            parts.append(f"{label} {stats[key]:.2f}")
    streams = sorted(((v.get("time", 0.0), k, v.get("calls", 0)) for k, v in stats.get("streams", {}).items()),
                     reverse=True)
    top = ", ".join(f"{k} {t:.2f} s in {n} call(s)" for t, k, n in streams[:most] if n)
    return "time " + ", ".join(parts) + (f"; slowest streams: {top}" if top else "")


def write_outputs(args: argparse.Namespace, result: Any, problem: Any, default: bool, log: logging.Logger,
                  extra: dict[str, Any] | None = None) -> None:
    """--output (the JSON document) and --render (or the default problem's GIF)."""
    if args.output is not None:
        args.output.write_text(json.dumps({**result.to_json(), **(extra or {})}, indent=1) + "\n")
        log.info("wrote %s", args.output)
    picture = args.render if args.render is not None else (
        unused_name(project_defaults()["default-picture"]) if default and problem is not None and "render" in problem.hooks else None)
    if result.solved and picture is not None and problem is not None:
        from tamp.api import render_plan

        written = render_plan(problem, result, str(picture))
        if not args.quiet:
            print(f"tamp: picture of the plan: {written}", file=sys.stderr)


def cmd_check(args: argparse.Namespace) -> int:
    from tamp.check import check_files

    report = check_files(resolve_files(args.files, need_problem=False, domain=args.domain, stream=args.stream), strict_pddl=args.strict_pddl,
                         only=args.problem)
    for warning in report.warnings:
        print(warning.format(), file=sys.stderr)
    for err in report.errors:
        text = err.format()
        print(text if err.location else f"tamp: {text}", file=sys.stderr)
    if report.errors:
        print(f"tamp check: {len(report.errors)} error(s)", file=sys.stderr)
        return Status.ERROR.exit_code
    for line in report.summary:
        print(line)
    print(f"tamp check: no errors, {len(report.warnings)} warning(s)" if report.warnings else "tamp check: no errors")
    return 0


def cmd_problems(args: argparse.Namespace) -> int:
    from tamp.loading import list_problems

    files = args.files or [project_defaults()["default-problem"]]
    path = Path(files[0])
    path = path / "problem.py" if path.is_dir() else path
    for name, doc in list_problems(path):
        label = name or "(module-level problem)"
        print(f"{label:20} {doc}".rstrip())
    return 0


def setup_logging(verbose: int, quiet: bool) -> None:
    level = logging.ERROR if quiet else (logging.DEBUG if verbose > 1 else logging.INFO if verbose else logging.WARNING)
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("tamp: %(message)s"))
    root = logging.getLogger("tamp")
    root.handlers[:] = [handler]
    root.setLevel(level)
    root.propagate = False


def emit_failure(status: Status, message: str, location: Location | None = None, out: Any = None) -> None:
    """The one JSON object of a run that ended before a result: the shape of a result, with the
    error's location as data when it has one (``file``, ``line``, ``column`` in a PDDL or stream
    file; ``file``, ``path`` in a problem.py's data)."""
    from tamp.solution import Solution

    document = Solution(status, None, None, {}, message).to_json()
    document["location"] = None if location is None else location.to_json()
    print(json.dumps(document), file=out or sys.stdout, flush=True)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``tamp`` console script; returns the exit code."""
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # a usage error: with --json, still one JSON object on stdout
        if exc.code not in (0, None) and "--json" in argv:
            emit_failure(Status.ERROR, "bad command-line options (see the usage on stderr)")
        return int(exc.code or 0) if isinstance(exc.code, int) else 2
    setup_logging(getattr(args, "verbose", 0), getattr(args, "quiet", False))
    as_json = getattr(args, "json", False)
    try:
        if args.command == "bench":
            return cmd_bench(args)
        if args.command == "check":
            return cmd_check(args)
        if args.command == "problems":
            return cmd_problems(args)
        if args.command == "batch":
            return cmd_batch(args)
        return cmd_solve(args)
    except TampError as err:
        text = err.format()
        print(text if err.location else f"tamp: {text}", file=sys.stderr)
        if as_json:
            emit_failure(Status.ERROR, text, err.location)
        return Status.ERROR.exit_code
    except BrokenPipeError:  # `tamp solve ... | head -1`: the reader has gone; nothing more to say
        try:
            sys.stdout = open(os.devnull, "w")
        except OSError:
            pass
        return 0
    except RecursionError:  # formulas nested hundreds deep: say so, do not crash
        message = "the input is nested too deeply to read (formulas nested hundreds of levels deep?)"
        print(f"tamp: error: {message}", file=sys.stderr)
        if as_json:
            emit_failure(Status.ERROR, message)
        return Status.ERROR.exit_code
    except KeyboardInterrupt:
        print("tamp: interrupted", file=sys.stderr)
        if as_json:
            emit_failure(Status.INTERRUPTED, "interrupted")
        return Status.INTERRUPTED.exit_code
    except Exception as exc:  # a bug in tamp: say so plainly, keep the details for -v
        print(f"tamp: internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
        if getattr(args, "verbose", 0):
            traceback.print_exc()
        if as_json:
            emit_failure(Status.ERROR, f"internal error: {exc}")
        return EXIT_INTERNAL_ERROR


if __name__ == "__main__":
    sys.exit(main())
