"""The queries of one map: its own, a seeded sample of its ``.scen`` file, explicit pairs and
seeded random pairs, each checked against the grid the units plan on."""

from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from scipy import ndimage

import maps
from maps.catalog import CatalogEntry
from maps.errors import MapFormatError
from maps.grid import GridMap
from maps.movingai import Scenario
from maps.yamlfile import short_repr
from planners.geometry.clearance import clearances

if TYPE_CHECKING:
    from study.experiment.spec import Experiment, MapRef

# Random draws per wanted query before giving up: enough for maps whose free space is mostly
# one component, and a bound on the time a hopeless request (a minimum distance longer than
# the map) can take.
RANDOM_TRIES_PER_QUERY = 200


def _file_entry(path: Path) -> CatalogEntry:
    """A catalogue-like entry for a map file, so that its own queries load like a shipped map's:
    a ``.map`` file's ``<file>.scen`` beside it, a hand-drawn grid YAML's named queries."""
    scenarios = None
    if path.suffix.lower() == ".map":
        scen = path.with_name(path.name + ".scen")
        scenarios = scen if scen.is_file() else None
    elif path.suffix.lower() in (".yaml", ".yml"):
        from maps.gridyaml import is_grid_yaml
        from maps.yamlfile import read_yaml_mapping

        scenarios = path if is_grid_yaml(read_yaml_mapping(path)) else None
    return CatalogEntry(path.stem, "file", path, "", "", scenario_path=scenarios)


def _cell_problem(grid: GridMap, cell: tuple[int, int]) -> str | None:
    x, y = cell
    if not grid.in_bounds(x, y):
        return f"is off the {grid.width}x{grid.height} map (width x height)"
    if not grid.is_free(x, y):
        return "is a blocked cell"
    return None


def _standing_cells(grid: GridMap, clearance_m: float | None) -> np.ndarray:
    """The free cells a query may start or end in: every free cell, or with ``clearance_m``
    those whose centre is at least that far from every blocked (or off-map) cell's square."""
    occupancy = np.ascontiguousarray(grid.occupancy, dtype=bool)
    free = ~occupancy
    if clearance_m is None:
        return free
    ys, xs = np.nonzero(free)
    centres = np.column_stack([xs + 0.5, ys + 0.5]).astype(np.float64)
    standing = np.zeros_like(free)
    standing[ys, xs] = clearances(occupancy, centres) * grid.resolution_m >= clearance_m - 1e-9
    return standing


def _random_pairs(
    grid: GridMap,
    count: int,
    seed: int,
    label: str,
    min_cells: float,
    movement: str,
    clearance_m: float | None = None,
) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """Up to ``count`` distinct connected pairs of free cells at least ``min_cells`` apart
    (with ``clearance_m``, of cells at least that far from obstacles: `_standing_cells`).

    Each draw takes such a cell uniformly, then one of its connected component uniformly;
    draws too close together, or repeating a pair (in either direction), are rejected.
    """
    free = ~np.asarray(grid.occupancy, dtype=bool)
    # Without corner cutting a diagonal needs both side cells free, so 4-connectivity decides.
    structure = np.ones((3, 3), dtype=bool) if movement == "8-corner-cutting" else None
    labels, _ = ndimage.label(free, structure=structure)
    ys, xs = np.nonzero(_standing_cells(grid, clearance_m))
    if len(xs) < 2:
        return []
    component = labels[ys, xs]
    by_component = np.argsort(component, kind="stable")
    sizes = np.bincount(component)
    offsets = np.cumsum(sizes) - sizes
    rng = np.random.default_rng([seed, _stable_int(label)])
    tries = RANDOM_TRIES_PER_QUERY * count
    a = rng.integers(len(xs), size=tries)
    b = by_component[offsets[component[a]] + rng.integers(0, sizes[component[a]])]
    far = np.hypot(xs[a] - xs[b], ys[a] - ys[b]) >= min_cells - 1e-9
    pairs = []
    seen = set()
    for i in np.flatnonzero((a != b) & far):
        unordered = (min(a[i], b[i]), max(a[i], b[i]))
        if unordered in seen:
            continue
        seen.add(unordered)
        pairs.append(((int(xs[a[i]]), int(ys[a[i]])), (int(xs[b[i]]), int(ys[b[i]]))))
        if len(pairs) == count:
            break
    return pairs


def _stable_int(text: str) -> int:
    """An integer from ``text`` that is the same in every process (unlike ``hash``)."""
    # surrogateescape: a map named by a file name that is not UTF-8 keeps its bytes.
    return int.from_bytes(
        hashlib.sha256(text.encode("utf-8", "surrogateescape")).digest()[:8], "big"
    )


def map_queries(
    experiment: Experiment,
    ref: MapRef,
    base: GridMap,
    grid: GridMap,
    where: str,
    problems: list[str],
) -> list[tuple[str, tuple[int, int], tuple[int, int], float | None]]:
    """``(id, start, goal, reference_length)`` of every query of one map, in order."""
    spec = experiment.queries
    found: list[tuple[str, tuple[int, int], tuple[int, int], float | None]] = []
    if spec.own or spec.scen is not None:
        found.extend(_file_queries(experiment, ref, base, grid, where, problems))
    for index, pair in enumerate(spec.pairs):
        found.append((pair.id, pair.start, pair.goal, None))
        for label, cell in (("start", pair.start), ("goal", pair.goal)):
            problem = _cell_problem(grid, cell)
            if problem:
                problems.append(
                    f"queries.pairs[{index}] ({pair.id}) on {where}: {label} {cell} {problem}"
                )
    if spec.random is not None:
        wanted = spec.random.count
        min_cells = spec.random.min_cells(grid)
        clearance_m = spec.random.clearance_m
        pairs = _random_pairs(
            grid,
            wanted,
            spec.random.seed,
            ref.label,
            min_cells,
            experiment.movement,
            clearance_m,
        )
        if len(pairs) < wanted:
            cells = "free cells" if clearance_m is None else f"cells {clearance_m:g} m clear"
            lower = "" if clearance_m is None else ", the clearance"
            problems.append(
                f"queries.random on {where}: found only {len(pairs)} of {wanted} pairs of "
                f"{cells} at least {min_cells:g} cells apart in one connected component "
                f"in {RANDOM_TRIES_PER_QUERY * wanted} draws; lower the count{lower} or the "
                "minimum distance"
            )
        found.extend((f"random-{i}", s, g, None) for i, (s, g) in enumerate(pairs))
    ids = [q[0] for q in found]
    repeated = sorted({i for i in ids if ids.count(i) > 1})
    if repeated:
        problems.append(
            f"queries on {where}: query id {', '.join(map(short_repr, repeated))} is used twice; "
            "give the pairs other ids"
        )
    return found


def _file_queries(
    experiment: Experiment,
    ref: MapRef,
    base: GridMap,
    grid: GridMap,
    where: str,
    problems: list[str],
) -> list[tuple[str, tuple[int, int], tuple[int, int], float | None]]:
    """The map's own queries and the ``.scen`` sample (cells of the map as loaded)."""
    entry = maps.entry(ref.map) if ref.in_catalogue else _file_entry(Path(ref.map))
    if entry.scenario_path is None:
        return []
    sample = experiment.queries.scen if entry.scenario_path.suffix == ".scen" else None
    if not experiment.queries.own and sample is None:
        return []
    if not math.isclose(grid.resolution_m, base.resolution_m, rel_tol=1e-9):
        problems.append(
            f"queries.map/queries.scen on {where}: the map's own queries are cells of its "
            f"{base.resolution_m:g} m grid, not of the experiment's {grid.resolution_m:g} m "
            "one; use pairs or random queries with resolution_m"
        )
        return []
    try:
        scenarios = entry.queries(base)
    except MapFormatError as exc:
        problems.append(f"queries on {where}: its queries do not load: {exc}")
        return []
    chosen: list[tuple[str, Scenario]] = []
    if experiment.queries.own:
        chosen.extend((s.name, s) for s in scenarios)
    if sample is not None:
        rng = np.random.default_rng([sample.seed, _stable_int(ref.label)])
        count = min(sample.sample, len(scenarios))
        picked = np.sort(rng.choice(len(scenarios), size=count, replace=False))
        chosen.extend((f"scen-{scenarios[i].line}", scenarios[i]) for i in picked)
    result = []
    for query_id, s in chosen:
        for label, cell in (("start", s.start), ("goal", s.goal)):
            problem = _cell_problem(grid, cell)
            if problem:
                problems.append(f"query {query_id} on {where}: {label} {cell} {problem}")
        # .scen optimal lengths are for 8-connected moves without corner cutting only.
        reference = s.optimal_length if experiment.movement == "8" else None
        result.append((query_id, s.start, s.goal, reference))
    return result
