"""The Benchmark's results as typed rows for the Parquet table: OMPL's log read back by its own
converter, every value typed by the kind its column declares, the status in words."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path
from typing import Any

import pandas as pd
from ompl import base as ob
from ompl import tools as ot

from maps.grid import GridMap
from planners.lookup import planner_spec, with_movement
from study.columns import PARQUET_RENAMES, TEXT
from study.run.log_text import utf8_text
from study.run.provenance import provenance
from study.units import (
    PlannerConfig,
    Unit,
    map_family,
)

# OMPL's status enum, value -> name, as its log and database number them.
STATUS_NAMES: dict[int, str] = {
    member.value: name.lower().replace("_", " ")
    for name, member in type(ob.PlannerStatus.EXACT_SOLUTION).__members__.items()
    if name != "TYPE_COUNT"
}


# OMPL's planners name their real-valued properties REAL, and BIT* also DOUBLE.
REAL_KINDS = ("REAL", "DOUBLE")


def _typed(kind: str, text: str) -> Any:
    if text in ("", "nan", "inf", "-inf"):
        # pd.NA keeps a missing integer or boolean from turning its column into floats.
        return float("nan") if kind in REAL_KINDS else (None if kind == TEXT else pd.NA)
    if kind in REAL_KINDS:
        return float(text)
    if kind in ("INTEGER", "ENUM"):
        return int(float(text))
    if kind == "BOOLEAN":
        return text not in ("0", "false")
    return text


def rows_from_experiment(
    benchmark: ot.Benchmark, unit: Unit, grid: GridMap
) -> list[dict[str, Any]]:
    """One typed row per recorded run: the unit's identity and settings (``grid``'s cell size
    among them), OMPL's and our columns, provenance.

    Column names are the database's (spaces → ``_``), renamed by
    :data:`study.columns.PARQUET_RENAMES` where a unit belongs in the name; ``status`` is the
    status's name; ``solved`` means an exact solution whose path passed the exact grid check
    (``ompl_solved`` is OMPL's own flag, true for approximate solutions too).
    """
    exp = benchmark.getRecordedExperimentData()
    configs = {c.name: c for c in unit.planners}
    base = {
        "experiment": unit.experiment,
        "unit_key": unit.key(),
        "map": utf8_text(unit.map),
        "map_family": map_family(unit.map_file),
        # What rebuilds the unit's grid for figures (row_map): the file, loader options, resampling.
        "map_source": utf8_text(unit.map_source),
        "map_options": json.dumps(dict(unit.map_options), sort_keys=True),
        "resolution_m": float("nan") if unit.resolution_m is None else unit.resolution_m,
        # Metres per cell of the grid the runs planned on: what converts every cell column.
        "cell_size_m": grid.resolution_m,
        "query_id": unit.query_id,
        "start_x": unit.start[0],
        "start_y": unit.start[1],
        "goal_x": unit.goal[0],
        "goal_y": unit.goal[1],
        "reference_length_cells": (
            float("nan") if unit.reference_length is None else unit.reference_length
        ),
        "movement": unit.movement,
        "safety_distance_cells": unit.safety_distance_cells,
        "safety_factor": unit.safety_factor,
        "robot": unit.robot,
        **{
            name: float("nan") if value is None else float(value)
            for name, value in (
                ("robot_radius_m", unit.robot_radius_m),
                ("inflation_radius_m", unit.inflation_radius_m),
                ("cost_scaling_factor", unit.cost_scaling_factor),
            )
        },
        "seed": unit.seed,
        "time_limit_s": unit.time_limit_s,
        "memory_limit_mb": unit.memory_limit_mb,
        "started_at": exp.startTime.isoformat() if exp.startTime else None,
        **provenance(),
    }
    rows = []
    for planner in exp.planners:
        name = planner.name.removeprefix("geometric_")
        config = configs[name]
        smoothing, search_config = _smoothing_columns(config, unit.movement)
        for index, run in enumerate(planner.runs):
            row = dict(
                base,
                planner_config=name,
                planner=config.planner,
                params=json.dumps(config.param_dict, sort_keys=True),
                smoothing=smoothing,
                search_config=search_config,
                run=index,
            )
            for key, text in run.to_dict().items():
                label, kind = key.rsplit(" ", 1)
                column = "_".join(label.split())
                row[PARQUET_RENAMES.get(column, column)] = _typed(kind, text)
            row["status"] = STATUS_NAMES.get(row["status_code"], "unknown")
            row["solved"] = bool(
                row["status"] == "exact solution" and row.get("path_valid") is True
            )
            rows.append(row)
    del exp
    return rows


def _smoothing_columns(config: PlannerConfig, movement: str) -> tuple[str, str]:
    """A grid configuration's smoothing in words, and what decides its cell path (the planner
    and its resolved search parameters, as JSON); empty for an OMPL planner."""
    spec = planner_spec(config.planner)
    if not spec.grid:
        return "", ""
    resolved = spec.resolve(with_movement(config.planner, config.param_dict, movement))
    search = {"planner": config.planner, **spec.search_params(resolved)}
    return spec.smoothing(resolved), json.dumps(search, sort_keys=True)


def saved_log(benchmark: ot.Benchmark) -> str:
    """The Benchmark's log, through a private temporary file (OMPL writes only to files)."""
    with tempfile.TemporaryDirectory(prefix="study-log-") as folder:
        path = Path(folder) / "unit.log"
        benchmark.saveResultsToFile(str(path))
        return path.read_text()
