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


def _checkers_bullet(runs: pd.DataFrame) -> str | None:
    """The sampling planners' Python checkers: their cost is inside every time, never apart."""
    pairs = configurations(runs)
    sampling = [c for c, p in pairs.items() if planner_group(p).key == "sampling"]
    if not sampling:
        return None
    rows = runs[runs["planner_config"].isin(sampling)]
    counts = [
        f"{c.removesuffix('_checks').replace('_', ' ')} checks {human.count(rows[c].median())}"
        for c in sorted(runs.columns)
        if c.endswith("_checks") and rows[c].notna().any()
    ]
    counted = (
        f" The planners that report them made a median of {', '.join(counts)} per run."
        if counts
        else ""
    )
    return (
        "The sampling planners check states and motions through this study's exact grid "
        "checkers, written in Python: every check crosses from OMPL's C++ into Python, and "
        "that cost is inside their times; it is not measured apart, so their times are "
        "those of OMPL with Python checkers, not with native ones." + counted
    )


def _machine_bullet(runs: pd.DataFrame, manifest: dict) -> str:
    first = runs.iloc[0]
    hosts = sorted(set(runs["host"])) if "host" in runs else []
    warm = runs.drop_duplicates("unit_key")["unit_warm_up_s"] if "unit_warm_up_s" in runs else None
    text = (
        f"One machine ({', '.join(f'`{h}`' for h in hosts)}: {first.get('cpu')}, "
        f"{first.get('cpu_count')} CPUs, {first.get('platform')}), engine "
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


def not_measured(runs: pd.DataFrame, manifest: dict) -> list[str]:
    """The limits of the measurement, each from the results that have it."""
    bullets = [_maps_bullet(runs), _checkers_bullet(runs), _machine_bullet(runs, manifest)]
    narrowing = manifest.get("narrowing")
    if narrowing and any(v for v in narrowing.values()):
        given = ", ".join(f"{k} {v}" for k, v in narrowing.items() if v)
        bullets.append(
            f"The run was narrowed ({given}): fewer queries, runs or planners than the "
            "experiment file names, so the intervals are wider than the full study's."
        )
    return [b for b in bullets if b]
