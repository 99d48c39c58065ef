"""The speed results page of the documentation: the benchmarks run in turn, their output as
printed.

Each benchmark of :data:`BENCHMARKS` runs in a process of its own, one after the other (never
two at once: they time the same cores), with the arguments listed there; its standard output
goes on the page verbatim under the command that printed it, with its wall time and the
machine's load average before and after it, so that a reader can tell a quiet run from a busy
one. The page's header names the commit (and whether the checkout had uncommitted changes), the
date, the machine and the software, as the study's results pages do. Nothing on the page is
typed by hand. A benchmark that fails is on the page with its exit status and the last lines
of its error output, and the command exits with status 1.

Run with ``python -m benchmarks.speed_page [--out docs/results/speed.md] [--only NAME,NAME]``
from the repository root (all of them take about a quarter of an hour on 2 cores).
"""

from __future__ import annotations

import argparse
import os
import shlex
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

from study.results import atomic_write_text
from study.run.provenance import provenance

PAGE = Path("docs") / "results" / "speed.md"
# What a failed benchmark's section keeps of its error output.
ERROR_LINES = 20


@dataclass(frozen=True)
class Benchmark:
    """One section of the page: ``python -m benchmarks.<module> <args>``."""

    module: str
    title: str
    args: tuple[str, ...] = ()

    @property
    def command(self) -> str:
        """The command as a reader would type it."""
        return shlex.join(["python", "-m", f"benchmarks.{self.module}", *self.args])


# In the order of the page. Sizes are each benchmark's own defaults where those take a few
# minutes at most, smaller where stated, so that the whole page is one sitting.
BENCHMARKS = (
    Benchmark("peer_speed", "Against the planners a user would pick instead", ("--queries", "20")),
    Benchmark("jps_speed", "Jump Point Search: cell scan, block scan, JPS+", ("--queries", "10")),
    Benchmark("solve_overhead", "The fixed cost of a call", ("--calls", "1000")),
    Benchmark("solve_many", "Many queries on one map in one call", ("--repeats", "3")),
    Benchmark("adapter_cost", "The OMPL adapter's own cost", ("--repeats", "2")),
    Benchmark("paper_maps", "The paper's Table II on the reconstructed maps", ("--repeat", "21")),
    Benchmark("smoothers", "Smoothing the same cell paths", ("--repeat", "7")),
    Benchmark("any_angle", "Any-angle against the grid", ("--queries", "10", "--repeats", "2")),
    Benchmark("bidirectional_stop", "What the first-meeting stop costs", ("--queries", "20")),
    Benchmark("unit_start", "The fixed cost of a unit", ("--repeat", "1")),
    Benchmark("compile_time", "Cold compile time of the kernels"),
)


@dataclass(frozen=True)
class Outcome:
    """What running one benchmark gave."""

    benchmark: Benchmark
    status: int
    stdout: str
    stderr: str
    wall_s: float
    load_before: float
    load_after: float


def _code() -> dict:
    """The checkout's code and machine facts now (not cached: the checkout may change)."""
    return dict(provenance.__wrapped__())


def _load() -> float:
    """The machine's one-minute load average (NaN where the system does not tell)."""
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def run_benchmark(benchmark: Benchmark) -> Outcome:
    """Run ``benchmark`` in a process of its own from the repository root and wait for it."""
    before, t0 = _load(), time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", f"benchmarks.{benchmark.module}", *benchmark.args],
        capture_output=True,
        text=True,
        errors="backslashreplace",
        check=False,
    )
    return Outcome(
        benchmark,
        done.returncode,
        done.stdout,
        done.stderr,
        time.perf_counter() - t0,
        before,
        _load(),
    )


def _fenced(text: str) -> list[str]:
    """``text`` as a fenced block that no line of it can close."""
    fence = "```"
    while fence in text:
        fence += "`"
    return [f"{fence}text", text.rstrip("\n"), fence]


def section(outcome: Outcome, cores: int) -> list[str]:
    """The page's section of one benchmark."""
    b = outcome.benchmark
    lines = [
        f"## {b.title}",
        "",
        f"`{b.command}`: {outcome.wall_s:.0f} s wall; load average {outcome.load_before:.2f} "
        f"before and {outcome.load_after:.2f} after, on {cores} cores. Method: the docstring "
        f"of `benchmarks/{b.module}.py`.",
        "",
    ]
    if outcome.status != 0:
        tail = "\n".join(outcome.stderr.rstrip("\n").splitlines()[-ERROR_LINES:])
        lines += [f"**Failed** with exit status {outcome.status}; its error output ends:", ""]
        lines += [*_fenced(tail or "(nothing)"), ""]
    if outcome.stdout.strip():
        lines += [*_fenced(outcome.stdout), ""]
    return lines


def page_markdown(
    outcomes: Sequence[Outcome], *, command: str, written: datetime, prov: dict, changed: bool
) -> str:
    """The whole page: title, header (``prov``: the code and machine when the benchmarks
    started; ``changed``: whether the checkout changed while they ran), one section per
    benchmark."""
    state = "with uncommitted changes" if prov.get("dirty") else "no uncommitted changes"
    cores = int(prov.get("cpu_count") or 0)
    lines = [
        "# Speed benchmarks",
        "",
        "Every benchmark below was run by one command, one at a time, and its output is as it "
        "printed it; {doc}`../design/speed` says what each measures and how it is timed.",
        "",
        f"- **Written by**: `{command}`, {written.strftime('%Y-%m-%d %H:%M')} UTC",
        f"- **Code**: commit `{str(prov.get('commit', 'unknown'))[:12]}` ({state})"
        + ("; **the checkout changed while the benchmarks ran**" if changed else ""),
        f"- **Machine**: `{prov.get('host')}`, {prov.get('cpu')}, {cores} cores; "
        f"{prov.get('platform')}",
        f"- **Software**: Python {prov.get('python_version')}, OMPL {prov.get('ompl_version')}, "
        f"numpy {prov.get('numpy_version')}, numba {prov.get('numba_version')}",
        "",
    ]
    for outcome in outcomes:
        lines += section(outcome, cores)
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=PAGE, help=f"the page (default {PAGE})")
    names = [b.module for b in BENCHMARKS]
    parser.add_argument(
        "--only",
        metavar="NAME,NAME",
        help=f"only these benchmarks, in the page's order (of: {', '.join(names)})",
    )
    args = parser.parse_args(argv)
    chosen = BENCHMARKS
    if args.only is not None:
        wanted = [n.strip() for n in args.only.split(",") if n.strip()]
        unknown = [n for n in wanted if n not in names]
        if unknown or not wanted:
            parser.error(f"--only: expected names of {', '.join(names)}, got {args.only!r}")
        chosen = tuple(b for b in BENCHMARKS if b.module in wanted)
    words = ["python", "-m", "benchmarks.speed_page"]
    if args.out != PAGE:
        words += ["--out", str(args.out)]
    if args.only is not None:
        words += ["--only", args.only]
    # The code the benchmarks run is the checkout's when they start; each process imports it.
    before = _code()
    outcomes = []
    for benchmark in chosen:
        print(f"speed_page: {benchmark.command} …", file=sys.stderr, flush=True)
        outcomes.append(run_benchmark(benchmark))
    text = page_markdown(
        outcomes,
        command=shlex.join(words),
        written=datetime.now(UTC),
        prov=before,
        changed=_code() != before,
    )
    try:
        atomic_write_text(args.out, text + "\n")
    except OSError as exc:
        parser.error(f"cannot write {args.out}: {exc.strerror or exc}")
    print(args.out)
    failed = [o.benchmark.module for o in outcomes if o.status != 0]
    if failed:
        print(f"speed_page: failed: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
