"""What a results folder does not measure, said from its own columns and manifest."""

from __future__ import annotations

import pandas as pd

import maps
from study.figures.style import configurations, planner_group
from study.report import human


def _maps_bullet(runs: pd.DataFrame) -> str | None:
    """The maps that are the catalogue's reconstructions or rasterisations, by its words."""
    known = set(maps.catalog_names())
    described = {
        name: maps.entry(name).description for name in dict.fromkeys(runs["map"]) if name in known
    }
    rebuilt = [n for n, d in described.items() if "reconstruct" in d or "rasteris" in d]
    if not rebuilt:
        return None
    return (
        f"The maps {', '.join(f'`{n}`' for n in rebuilt)} are this project's reconstructions "
        "or rasterisations (the catalogue's words: "
        f"{'; '.join(sorted({described[n] for n in rebuilt}))}), not the originals: a "
        "difference from a published number may come from the map."
    )


def checker_handicap(runs: pd.DataFrame) -> str | None:
    """The sampling planners' Python checkers in numbers: the share of their runs spent inside
    them and the checks a run made (the ``work`` columns), or ``None`` without them."""
    pairs = configurations(runs)
    sampling = [c for c, p in pairs.items() if planner_group(p).key == "sampling"]
    if not sampling or "checker_share" not in runs:
        return None
    rows = runs[runs["planner_config"].isin(sampling)]
    share = rows["checker_share"].dropna()
    if share.empty:
        return None
    checks = rows["state_checks"] + rows["motion_checks"]
    per_check = (rows["checker_time_s"] / checks.where(checks > 0)).median()
    return (
        "The sampling planners check states and motions through this study's exact grid "
        "checkers, written in Python: a median "
        f"{human.percent(100 * share.median())} of each of their runs went inside them "
        f"({human.count(rows['motion_checks'].median())} motion and "
        f"{human.count(rows['state_checks'].median())} state checks a run, "
        f"{human.count(rows['cells_examined'].median())} cells examined, "
        f"{human.duration(per_check)} a check), and more in the C++ → Python crossing of "
        "every check, which no timer sees; compiled checkers would give them more iterations "
        "in the same time, so their times and lengths are those of OMPL with Python checkers."
    )


def grid_time_parts(runs: pd.DataFrame) -> str | None:
    """What a grid planner's time to solution holds, in medians over its runs: the search
    inside the run, the smoothing and the rest (``overhead_time_s``); ``None`` without it."""
    if "overhead_time_s" not in runs:
        return None
    rows = runs[runs["overhead_time_s"].notna()]
    if rows.empty:
        return None
    overhead = rows.groupby("planner_config")["overhead_time_s"].median()
    return (
        "A grid planner's time to solution is its search inside the run, its smoothing and the "
        "rest — the adapter's set-up, its result and OMPL path, and what OMPL's Benchmark adds "
        "to every planner's run (its termination condition's thread) — each its own column "
        "(`search_time_in_run_s`, `smoothing_time_s`, `overhead_time_s`): here a median "
        f"{human.duration(rows['search_time_in_run_s'].median())} of search, "
        f"{human.duration(rows['smoothing_time_s'].median())} of smoothing and "
        f"{human.duration(rows['overhead_time_s'].median())} of the rest per run (the rest "
        f"{human.duration(overhead.min())} to {human.duration(overhead.max())} by "
        "configuration)."
    )


def _machine_bullet(runs: pd.DataFrame, manifest: dict) -> str:
    first = runs.iloc[0]
    hosts = sorted(set(runs["host"])) if "host" in runs else []
    warm = runs.drop_duplicates("unit_key")["unit_warm_up_s"] if "unit_warm_up_s" in runs else None
    text = (
        f"One machine ({', '.join(f'`{h}`' for h in hosts)}: {first.get('cpu')}, "
        f"{first.get('cpu_count')} CPUs, {first.get('platform')}), backend "
        f"{manifest.get('engine')}. Its load from other work during the run was not recorded: "
        "times are comparable within this run (each unit runs its planners side by side), "
        "not with another machine's or another run's."
    )
    if warm is not None and warm.notna().any():
        text += (
            " Compiling or loading the grid planners' kernels (median "
            f"{human.duration(warm.median())} per unit) is outside every timed run."
        )
    return text


def not_measured(
    runs: pd.DataFrame, manifest: dict, *, checkers_measured: bool | None = None
) -> list[str]:
    """The limits of the measurement, each from the results that have it.

    ``checkers_measured``: whether :func:`checker_handicap` found the checkers' numbers, for a
    caller that has them already (found here otherwise)."""
    if checkers_measured is None:
        checkers_measured = checker_handicap(runs) is not None
    checkers = (
        "The sampling planners run on this study's exact grid checkers, written in Python, not "
        "on compiled ones: their times and lengths are those of OMPL with Python checkers (the "
        'share of their runs spent inside them is under "Time to solution").'
        if checkers_measured
        else None
    )
    bullets = [_maps_bullet(runs), checkers, _machine_bullet(runs, manifest)]
    narrowing = manifest.get("narrowing")
    if narrowing and any(v for v in narrowing.values()):
        given = ", ".join(f"{k} {v}" for k, v in narrowing.items() if v)
        bullets.append(
            f"The run was narrowed ({given}): fewer queries, runs or planners than the "
            "experiment file names, so the intervals are wider than the full study's."
        )
    return [b for b in bullets if b]
