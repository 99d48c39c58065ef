"""Experiments: YAML files naming maps, queries and planner configurations, expanded into units.

An experiment file says what to run; :meth:`Experiment.units` turns it into the
:class:`study.units.Unit` objects a runner executes. Every mistake in a file is found before
anything runs and reported together in one :class:`ExperimentError`, each problem naming the
file, the key (``planners.hybrid-s2.safety_distnce``) and what is valid there.

The format::

    name: paper                  # required; [A-Za-z0-9._-]+
    description: ...             # optional text
    seed: 2024                   # required, >= 0; unit seeds derive from it, the map and query
    movement: "8"                # "4", "8" (default) or "8-corner-cutting", for every planner
    runs: 5                      # runs per (query, configuration), OMPL's runCount (default 1)
    time_limit_s: 1.0            # per run (default 10)
    memory_limit_mb: 4096        # per run (default 4096)
    simplify: false              # OMPL's path simplification after each run (default false)
    resolution_m: 0.1            # optional: every map resampled to this cell size
    safety:                      # the metrics' safety settings and the planners' defaults
      distance_cells: 1          # whole cells >= 1 (default 1), or instead
      distance_m: 0.3            # metres, rounded up to whole cells on each map
      d: 5                       # the paper's safety factor (default 5)
      penalty: paper             # "paper" (default) or "cost"
    maps:                        # catalogue names, globs over them or over files, map files
      - paper-*
      - {map: ../hotel.building.yaml, options: {level: L2, resolution_m: 0.1}}
    queries:                     # any combination of:
      map: true                  # the map's own queries (a paper map's, every .scen line)
      scen: {sample: 10, seed: 1}                # a seeded sample of the map's .scen queries
      pairs: [{id: corridor, start: [0, 9], goal: [9, 0]}]   # on every map
      random: {count: 10, seed: 3, min_distance_cells: 5}    # connected free pairs
    planners:                    # configuration name -> registry name and parameters
      astar: {planner: astar}
      hybrid-s2: {planner: improved-hybrid-astar, safety_distance: 2}
    metrics: [length_cells, min_clearance_cells]   # optional; default all

Rules worth knowing:

* Paths (map files, globs over files) are relative to the experiment file's folder. A glob
  (``*``, ``?``, ``[``) matches catalogue names and files; its matches are taken sorted.
* ``movement`` is the experiment's: a configuration may not set it, because planners compared on
  different graphs are not comparable. The ``safety`` settings are defaults for the planners
  that have ``safety_distance``, ``d`` and ``penalty``, which a configuration may override;
  ``distance_m`` is converted to whole cells per map, so that planners and metrics agree.
* ``random`` draws pairs of distinct free cells in one connected component of the movement
  model (4-connectivity of free cells for ``"4"`` and ``"8"``, whose diagonals need both side
  cells free; 8-connectivity for ``"8-corner-cutting"``) at least a minimum Euclidean distance
  apart: ``min_distance_cells``, ``min_distance_m`` or ``min_distance_fraction`` (of the map's
  shorter side); none of them means any two different cells. Its ``seed`` and ``scen``'s
  default to the experiment's.
* Query ids: a map's own queries keep their names (``paper``, ``arena.map.scen:12``), sampled
  ``.scen`` queries are ``scen-<line>``, random ones ``random-<i>``, pairs their ``id``.
  ``.scen`` optimal lengths become :attr:`Unit.reference_length` only for movement ``"8"``,
  the model they were computed for.

Examples
--------
>>> exp = load_experiment("paper")
>>> units = exp.units(planners=["astar"], max_queries=1)
>>> len(units), units[0].map, units[0].query_id, [p.name for p in units[0].planners]
(3, 'paper-10x10', 'paper', ['astar'])
"""

from __future__ import annotations

import difflib
import fnmatch
import glob
import hashlib
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from scipy import ndimage

import maps
from maps.catalog import CatalogEntry
from maps.errors import MapFormatError
from maps.grid import GridMap
from maps.movingai import Scenario
from planners.errors import PlannerConfigError
from planners.movement import DEFAULT_MOVEMENT, MOVEMENTS
from planners.ompl import BASELINES, planner_names
from planners.registry import PLANNERS
from planners.security import safety_distance_cells
from study.benchmark import load_run_map
from study.metrics import PathMetrics
from study.units import (
    DEFAULT_SAFETY_DISTANCE_CELLS,
    DEFAULT_SAFETY_FACTOR,
    PlannerConfig,
    Unit,
    derive_seed,
)

EXPERIMENTS_DIR = Path(__file__).parent / "experiments"

TOP_LEVEL_KEYS = (
    "name",
    "description",
    "seed",
    "movement",
    "runs",
    "time_limit_s",
    "memory_limit_mb",
    "simplify",
    "resolution_m",
    "safety",
    "maps",
    "queries",
    "planners",
    "metrics",
)
SAFETY_KEYS = ("distance_cells", "distance_m", "d", "penalty")
PENALTIES = ("paper", "cost")
QUERY_KINDS = ("map", "scen", "pairs", "random")
MIN_DISTANCE_KEYS = ("min_distance_cells", "min_distance_m", "min_distance_fraction")
METRIC_NAMES = tuple(f.name for f in fields(PathMetrics))

NAME_PATTERN = "[A-Za-z0-9._-]+"
CONFIG_NAME_PATTERN = "[A-Za-z0-9._+-]+"
_NAME_CHARS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-")

# Random draws per wanted query before giving up: enough for maps whose free space is mostly
# one component, and a bound on the time a hopeless request (a minimum distance longer than
# the map) can take.
RANDOM_TRIES_PER_QUERY = 200
# An experiment file is a few kilobytes; anything this large is a wrong file.
MAX_EXPERIMENT_BYTES = 2**20

_UNIT_DEFAULTS = {f.name: f.default for f in fields(Unit)}
_GLOB_CHARS = frozenset("*?[")
_MISSING = object()


class ExperimentError(ValueError):
    """A malformed experiment file, or a request the experiment cannot satisfy.

    The message is one line: every problem, each prefixed by the file, joined by ``"; "``.

    Parameters
    ----------
    path : str or os.PathLike or None
        The experiment file.
    problems : iterable of str
        What is wrong, each naming the key and what is valid there.
    line : int, optional
        The 1-based line of the file, where there is one (YAML syntax errors).
    """

    def __init__(
        self,
        path: str | os.PathLike | None,
        problems: Iterable[str],
        line: int | None = None,
    ):
        self.path = None if path is None else os.fspath(path)
        self.line = line
        # Each problem on one line, so that the whole message is one line.
        self.problems = tuple(" ".join(str(p).split()) for p in problems)
        where = self.path if self.path is not None else "<experiment>"
        if line is not None:
            where = f"{where}:{line}"
        super().__init__("; ".join(f"{where}: {p}" for p in self.problems))


@dataclass(frozen=True)
class SafetySettings:
    """The experiment's safety distance and penalty (metrics and planner defaults).

    Exactly one of ``distance_cells`` and ``distance_m`` is set.
    """

    distance_cells: int | None = DEFAULT_SAFETY_DISTANCE_CELLS
    distance_m: float | None = None
    d: float = DEFAULT_SAFETY_FACTOR
    penalty: str = "paper"

    def cells(self, grid: GridMap) -> int:
        """The safety distance in whole cells on ``grid`` (metres rounded up)."""
        if self.distance_m is not None:
            return safety_distance_cells(grid, metres=self.distance_m)
        return int(self.distance_cells)


@dataclass(frozen=True)
class MapRef:
    """One map of an experiment, after glob expansion.

    Attributes
    ----------
    map : str
        A catalogue name, or a map file's absolute path.
    options : tuple of (key, value)
        Options for :func:`maps.load`, sorted by key.
    key : str
        Where the file lists it (``"maps[2]"``), for error messages.
    label : str
        A name independent of the machine: the catalogue name, or the path as the experiment
        file writes it; random and sampled queries are seeded with it.
    """

    map: str
    options: tuple[tuple[str, Any], ...] = ()
    key: str = ""
    label: str = ""

    @property
    def in_catalogue(self) -> bool:
        """Whether :attr:`map` is a catalogue name."""
        return self.map in maps.catalog_names()


@dataclass(frozen=True)
class QueryPair:
    """An explicit query, applied to every map."""

    id: str
    start: tuple[int, int]
    goal: tuple[int, int]


@dataclass(frozen=True)
class ScenSample:
    """A seeded sample of ``sample`` queries from each map's ``.scen`` file."""

    sample: int
    seed: int


@dataclass(frozen=True)
class RandomQueries:
    """``count`` random connected pairs per map, at least a minimum distance apart.

    At most one of the three minimum distances is set; none means any two different cells.
    """

    count: int
    seed: int
    min_distance_cells: float | None = None
    min_distance_m: float | None = None
    min_distance_fraction: float | None = None

    def min_cells(self, grid: GridMap) -> float:
        """The minimum Euclidean distance in cells on ``grid``."""
        if self.min_distance_m is not None:
            return self.min_distance_m / grid.resolution_m
        if self.min_distance_fraction is not None:
            return self.min_distance_fraction * min(grid.width, grid.height)
        return self.min_distance_cells or 0.0


@dataclass(frozen=True)
class QuerySettings:
    """Which queries every map gets, in the order map → scen → pairs → random."""

    own: bool = False
    scen: ScenSample | None = None
    pairs: tuple[QueryPair, ...] = ()
    random: RandomQueries | None = None


@dataclass(frozen=True)
class Experiment:
    """A parsed, validated experiment file.

    Attributes
    ----------
    name, description : str
        From the file.
    seed : int
        The base of every unit's seed (:func:`study.units.derive_seed`).
    maps : tuple of MapRef
        The maps, globs expanded, in file order.
    queries : QuerySettings
        Which queries each map gets.
    planner_configs : tuple of PlannerConfig
        The configurations as the file writes them (values converted to the parameters'
        types); :meth:`units` adds the experiment's movement and safety values to each.
    path : Path
        The file, absolute.
    text_sha256 : str
        The SHA-256 of the file's bytes, to record with results.
    movement, runs, time_limit_s, memory_limit_mb, simplify, resolution_m, safety, metrics
        The run settings (see the module docstring); ``metrics`` empty means all.
    """

    name: str
    seed: int
    maps: tuple[MapRef, ...]
    queries: QuerySettings
    planner_configs: tuple[PlannerConfig, ...]
    path: Path
    text_sha256: str
    description: str = ""
    movement: str = DEFAULT_MOVEMENT
    runs: int = _UNIT_DEFAULTS["runs"]
    time_limit_s: float = _UNIT_DEFAULTS["time_limit_s"]
    memory_limit_mb: float = _UNIT_DEFAULTS["memory_limit_mb"]
    simplify: bool = _UNIT_DEFAULTS["simplify"]
    resolution_m: float | None = None
    safety: SafetySettings = field(default_factory=SafetySettings)
    metrics: tuple[str, ...] = ()

    @property
    def config_names(self) -> tuple[str, ...]:
        """The planner configurations' names, in file order."""
        return tuple(c.name for c in self.planner_configs)

    def units(
        self,
        *,
        planners: Sequence[str] | None = None,
        max_queries: int | None = None,
        runs: int | None = None,
    ) -> list[Unit]:
        """Expand the experiment into units: one per (map, query), every configuration in each.

        Maps are loaded to compute their queries; problems that need a
        map — a pair on a blocked cell, too few random pairs, a map file that does not load —
        are all collected and raised together.

        Parameters
        ----------
        planners : sequence of str, optional
            Keep only these configurations (by name; file order is kept).
        max_queries : int, optional
            Keep the first ``max_queries`` queries of each map.
        runs : int, optional
            Runs per configuration instead of the file's.

        Returns
        -------
        list of Unit
            Maps in file order, queries in the order map → scen → pairs → random.

        Raises
        ------
        ExperimentError
            For an unknown configuration name, a bad argument, or any map-dependent problem.
        """
        configs = self._select(planners)
        problems = []
        for label, value in (("max_queries", max_queries), ("runs", runs)):
            if value is not None and (not _is_int(value) or value < 1):
                problems.append(f"argument {label}: expected a whole number >= 1, got {value!r}")
        if problems:
            raise ExperimentError(self.path, problems)
        units = []
        # Each (map, options) is listed once (the parser refuses repeats), so each loads once.
        for ref in self.maps:
            where = f"{ref.key} ({ref.label})"
            known_problems = len(problems)
            try:
                base, grid = self._load(ref)
            except ValueError as exc:  # MapFormatError, or a resolution the map cannot take
                problems.append(f"{where}: the map does not load: {exc}")
                continue
            queries = self._queries(ref, base, grid, where, problems)
            if not queries and len(problems) == known_problems:
                problems.append(
                    f"queries on {where}: none selected (the map has no queries of its own and "
                    "no .scen file); add pairs or random queries"
                )
            if max_queries is not None:
                queries = queries[:max_queries]
            cells = self.safety.cells(grid)
            planner_configs = tuple(self._configure(c, cells) for c in configs)
            for query_id, start, goal, reference in queries:
                units.append(
                    Unit(
                        experiment=self.name,
                        map=ref.map,
                        query_id=query_id,
                        start=start,
                        goal=goal,
                        planners=planner_configs,
                        # The label and options, not the file's absolute path: the same
                        # experiment gives the same seeds on every machine and checkout.
                        seed=derive_seed(self.seed, ref.label, ref.options, query_id),
                        map_options=ref.options,
                        resolution_m=self.resolution_m,
                        runs=self.runs if runs is None else runs,
                        time_limit_s=self.time_limit_s,
                        memory_limit_mb=self.memory_limit_mb,
                        movement=self.movement,
                        safety_distance_cells=cells,
                        safety_factor=self.safety.d,
                        simplify=self.simplify,
                        reference_length=reference,
                        metrics=self.metrics,
                    )
                )
        if problems:
            raise ExperimentError(self.path, problems)
        return units

    # -- expansion -------------------------------------------------------------------------
    def _select(self, names: Sequence[str] | None) -> tuple[PlannerConfig, ...]:
        if names is None:
            return self.planner_configs
        if isinstance(names, str):
            names = [names]
        valid = self.config_names
        unknown = [n for n in names if n not in valid]
        if unknown or not names:
            what = (
                f"no configuration {', '.join(map(repr, unknown))}"
                if unknown
                else "no configuration selected"
            )
            raise ExperimentError(
                self.path, [f"selected planners: {what}; valid: {', '.join(valid)}"]
            )
        wanted = set(names)
        return tuple(c for c in self.planner_configs if c.name in wanted)

    def _load(self, ref: MapRef) -> tuple[GridMap, GridMap]:
        """The map as loaded, and as the units use it (resampled if the experiment says so)."""
        base = maps.load(ref.map, **dict(ref.options))
        # The units' grid exactly as the benchmark will build it (study.benchmark).
        return base, load_run_map(ref.map, dict(ref.options), self.resolution_m)

    def _configure(self, config: PlannerConfig, cells: int) -> PlannerConfig:
        params = _with_experiment_values(
            config.planner, config.param_dict, self.movement, self.safety, cells
        )
        return PlannerConfig(config.name, config.planner, params)

    def _queries(
        self, ref: MapRef, base: GridMap, grid: GridMap, where: str, problems: list[str]
    ) -> list[tuple[str, tuple[int, int], tuple[int, int], float | None]]:
        """``(id, start, goal, reference_length)`` of every query of one map, in order."""
        spec = self.queries
        found: list[tuple[str, tuple[int, int], tuple[int, int], float | None]] = []
        if spec.own or spec.scen is not None:
            found.extend(self._file_queries(ref, base, grid, where, problems))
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
            pairs = _random_pairs(
                grid, wanted, spec.random.seed, ref.label, min_cells, self.movement
            )
            if len(pairs) < wanted:
                problems.append(
                    f"queries.random on {where}: found only {len(pairs)} of {wanted} pairs of "
                    f"free cells at least {min_cells:g} cells apart in one connected component "
                    f"in {RANDOM_TRIES_PER_QUERY * wanted} draws; lower the count or the "
                    "minimum distance"
                )
            found.extend((f"random-{i}", s, g, None) for i, (s, g) in enumerate(pairs))
        ids = [q[0] for q in found]
        repeated = sorted({i for i in ids if ids.count(i) > 1})
        if repeated:
            problems.append(
                f"queries on {where}: query id {', '.join(map(repr, repeated))} is used twice; "
                "give the pairs other ids"
            )
        return found

    def _file_queries(
        self, ref: MapRef, base: GridMap, grid: GridMap, where: str, problems: list[str]
    ) -> list[tuple[str, tuple[int, int], tuple[int, int], float | None]]:
        """The map's own queries and the ``.scen`` sample (cells of the map as loaded)."""
        entry = maps.entry(ref.map) if ref.in_catalogue else _file_entry(Path(ref.map))
        if entry.scenario_path is None:
            return []
        sample = self.queries.scen if entry.scenario_path.suffix == ".scen" else None
        if not self.queries.own and sample is None:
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
        if self.queries.own:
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
            reference = s.optimal_length if self.movement == "8" else None
            result.append((query_id, s.start, s.goal, reference))
        return result


# -- loading ---------------------------------------------------------------------------------
def shipped_experiments() -> list[str]:
    """The names of the experiments shipped in :data:`EXPERIMENTS_DIR`, sorted.

    >>> "paper" in shipped_experiments()
    True
    """
    return sorted(p.stem for p in EXPERIMENTS_DIR.glob("*.yaml"))


def load_experiment(name_or_path: str | os.PathLike) -> Experiment:
    """Read and validate an experiment: a shipped one by name, or any file.

    Parameters
    ----------
    name_or_path : str or os.PathLike
        An existing file, or the name of a shipped experiment (see
        :func:`shipped_experiments`).

    Returns
    -------
    Experiment

    Raises
    ------
    ExperimentError
        For a missing or unreadable file, invalid YAML (with the line), or any problem in the
        settings; all problems of a file are reported together.

    Examples
    --------
    >>> exp = load_experiment("indoor")
    >>> exp.safety.distance_m, exp.resolution_m
    (0.3, 0.1)
    """
    path = _locate(name_or_path)
    try:
        size = path.stat().st_size
        if size > MAX_EXPERIMENT_BYTES:
            raise ExperimentError(path, [f"{size:,} bytes is too large for an experiment file"])
        data = path.read_bytes()
        text = data.decode("utf-8")
    except FileNotFoundError:
        raise ExperimentError(path, ["file not found"]) from None
    except UnicodeDecodeError as exc:
        raise ExperimentError(
            path, [f"not UTF-8 text ({exc.reason} at byte {exc.start})"]
        ) from None
    except OSError as exc:
        raise ExperimentError(path, [f"cannot read the file ({exc.strerror})"]) from None
    try:
        raw = yaml.load(text, Loader=_UniqueKeyLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        problem = exc.problem or exc.context or "not valid YAML"
        raise ExperimentError(path, [f"invalid YAML: {problem}"], line=line) from None
    except yaml.YAMLError as exc:
        raise ExperimentError(path, [f"invalid YAML: {exc}"]) from None
    if not isinstance(raw, dict):
        kind = "an empty file" if raw is None else f"a {type(raw).__name__}"
        raise ExperimentError(
            path, [f"expected a mapping of settings at the top level, got {kind}"]
        )
    return _Parser(path).experiment(raw, hashlib.sha256(data).hexdigest())


def _locate(name_or_path: str | os.PathLike) -> Path:
    path = Path(name_or_path)
    if path.is_file():
        return path.resolve()
    text = os.fspath(name_or_path)
    if isinstance(name_or_path, str) and text and set(text) <= _NAME_CHARS:
        shipped = EXPERIMENTS_DIR / f"{text}.yaml"
        if shipped.is_file():
            return shipped
        raise ExperimentError(
            path,
            [
                "no such file or shipped experiment; shipped experiments: "
                + ", ".join(shipped_experiments())
            ],
        )
    return path.resolve()


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """The safe loader, refusing a key repeated in one mapping (PyYAML keeps the last one,
    which would silently drop a planner configuration)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                repeated = key in seen
            except TypeError:
                # An unhashable key: the base class reports it.
                continue
            if repeated:
                raise yaml.constructor.ConstructorError(
                    "while reading a mapping",
                    node.start_mark,
                    f"key {key!r} appears twice",
                    key_node.start_mark,
                )
            seen.add(key)
        return super().construct_mapping(node, deep)


class _Parser:
    """Builds an :class:`Experiment` from parsed YAML, collecting every problem on the way."""

    def __init__(self, path: Path):
        self.path = path
        self.folder = path.parent
        self.problems: list[str] = []

    def add(self, key: str, text: str) -> None:
        self.problems.append(f"{key}: {text}")

    def experiment(self, raw: dict[Any, Any], sha256: str) -> Experiment:
        for key in raw:
            if key not in TOP_LEVEL_KEYS:
                self.add(
                    str(key),
                    f"unknown key{_suggest(key, TOP_LEVEL_KEYS)}; valid keys: "
                    + ", ".join(TOP_LEVEL_KEYS),
                )
        for key in ("name", "seed", "maps", "queries", "planners"):
            if key not in raw:
                self.add(key, "missing (a required key)")
        name = raw.get("name", "")
        if "name" in raw and not _is_name(name):
            self.add("name", f"expected a name of the characters {NAME_PATTERN}, got {name!r}")
        description = raw.get("description", "")
        if not isinstance(description, str):
            self.add("description", f"expected text, got {description!r}")
        seed = self.integer(raw, "seed", low=0, default=0)
        movement = raw.get("movement", DEFAULT_MOVEMENT)
        # YAML reads `movement: 8` as a number; the models are named by strings.
        if _is_int(movement):
            movement = str(movement)
        if movement not in MOVEMENTS:
            self.add("movement", f"unknown movement {movement!r}; valid: {', '.join(MOVEMENTS)}")
            movement = DEFAULT_MOVEMENT
        runs = self.integer(raw, "runs", low=1, default=_UNIT_DEFAULTS["runs"])
        time_limit_s = self.number(
            raw, "time_limit_s", above=0.0, default=_UNIT_DEFAULTS["time_limit_s"]
        )
        memory_limit_mb = self.number(
            raw, "memory_limit_mb", above=0.0, default=_UNIT_DEFAULTS["memory_limit_mb"]
        )
        simplify = raw.get("simplify", _UNIT_DEFAULTS["simplify"])
        if not isinstance(simplify, bool):
            self.add("simplify", f"expected true or false, got {simplify!r}")
        resolution_m = self.number(raw, "resolution_m", above=0.0, default=None)
        safety = self.safety(raw.get("safety", {}))
        map_refs = self.maps(raw.get("maps", _MISSING))
        queries = self.queries(raw.get("queries", _MISSING), seed)
        configs = self.planners(raw.get("planners", _MISSING), movement, safety)
        metrics = self.metrics(raw.get("metrics", _MISSING))
        if self.problems:
            raise ExperimentError(self.path, self.problems)
        return Experiment(
            name=name,
            seed=seed,
            maps=map_refs,
            queries=queries,
            planner_configs=configs,
            path=self.path,
            text_sha256=sha256,
            description=description,
            movement=movement,
            runs=runs,
            time_limit_s=time_limit_s,
            memory_limit_mb=memory_limit_mb,
            simplify=simplify,
            resolution_m=resolution_m,
            safety=safety,
            metrics=metrics,
        )

    # -- scalar checks ----------------------------------------------------------------------
    def integer(self, data: Mapping, key: str, *, low: int, default: Any, where: str = "") -> Any:
        """``data[key]`` if it is a whole number >= ``low``; else a problem and ``default``."""
        value = data.get(key, default)
        if key in data and (not _is_int(value) or value < low):
            self.add(where or key, f"expected a whole number >= {low}, got {value!r}")
            return default
        return value

    def number(
        self,
        data: Mapping,
        key: str,
        *,
        default: Any,
        above: float | None = None,
        at_least: float | None = None,
        at_most: float | None = None,
        where: str = "",
    ) -> Any:
        """``data[key]`` as a float if it is a finite number in range; else a problem."""
        if key not in data:
            return default
        value = data[key]
        ranges = [
            f"{op} {bound:g}"
            for op, bound in ((">", above), (">=", at_least), ("<=", at_most))
            if bound is not None
        ]
        if not (
            _is_number(value)
            and (above is None or value > above)
            and (at_least is None or value >= at_least)
            and (at_most is None or value <= at_most)
        ):
            self.add(where or key, f"expected a number {' and '.join(ranges)}, got {value!r}")
            return default
        return float(value)

    def mapping(self, value: Any, key: str, valid: Sequence[str], what: str) -> dict | None:
        """``value`` if it is a mapping whose keys are all in ``valid``; else problems."""
        if not isinstance(value, dict):
            self.add(key, f"expected {what}, got {value!r}")
            return None
        for k in value:
            if k not in valid:
                self.add(
                    f"{key}.{k}",
                    f"unknown key{_suggest(k, valid)}; valid keys: {', '.join(valid)}",
                )
        return value

    # -- sections ---------------------------------------------------------------------------
    def safety(self, raw: Any) -> SafetySettings:
        data = self.mapping(raw, "safety", SAFETY_KEYS, "a mapping of " + ", ".join(SAFETY_KEYS))
        if data is None:
            return SafetySettings()
        if "distance_cells" in data and "distance_m" in data:
            self.add("safety", "give distance_cells or distance_m, not both")
        cells = self.integer(
            data,
            "distance_cells",
            low=1,
            default=DEFAULT_SAFETY_DISTANCE_CELLS,
            where="safety.distance_cells",
        )
        metres = self.number(data, "distance_m", above=0.0, default=None, where="safety.distance_m")
        d = self.number(data, "d", at_least=0.0, default=DEFAULT_SAFETY_FACTOR, where="safety.d")
        penalty = data.get("penalty", "paper")
        if penalty not in PENALTIES:
            self.add("safety.penalty", f"got {penalty!r}; valid: {', '.join(PENALTIES)}")
            penalty = "paper"
        return SafetySettings(
            distance_cells=None if metres is not None else cells,
            distance_m=metres,
            d=float(d),
            penalty=penalty,
        )

    def maps(self, raw: Any) -> tuple[MapRef, ...]:
        if raw is _MISSING:
            return ()
        if not isinstance(raw, list) or not raw:
            self.add(
                "maps",
                f"expected a non-empty list of catalogue names, globs or map files, got {raw!r}",
            )
            return ()
        refs: list[MapRef] = []
        first_listed: dict[tuple[str, tuple], str] = {}
        for index, item in enumerate(raw):
            key = f"maps[{index}]"
            options: tuple[tuple[str, Any], ...] = ()
            text = item
            if isinstance(item, dict):
                self.mapping(item, key, ("map", "options"), "a mapping")
                text = item.get("map")
                options = self.map_options(item.get("options", {}), f"{key}.options")
            if not isinstance(text, str) or not text:
                self.add(
                    key,
                    "expected a catalogue name, a glob, a map file or a mapping "
                    f"{{map: NAME, options: {{...}}}}, got {item!r}",
                )
                continue
            for target, label in self.expand(text, key):
                ref = MapRef(target, options, key, label)
                if (target, options) in first_listed:
                    self.add(key, f"{label} is already listed by {first_listed[target, options]}")
                    continue
                first_listed[target, options] = key
                refs.append(ref)
        return tuple(refs)

    def map_options(self, raw: Any, key: str) -> tuple[tuple[str, Any], ...]:
        if not isinstance(raw, dict):
            self.add(key, f"expected a mapping of maps.load options, got {raw!r}")
            return ()
        good = []
        for k, v in raw.items():
            if not isinstance(k, str) or not (v is None or isinstance(v, (str, int, float, bool))):
                self.add(f"{key}.{k}", f"expected a name and a plain value, got {v!r}")
                continue
            good.append((k, v))
        return tuple(sorted(good))

    def expand(self, text: str, key: str) -> list[tuple[str, str]]:
        """``(map, label)`` for a catalogue name, a glob or a file path."""
        names = maps.catalog_names()
        if text in names:
            return [(text, text)]
        if _GLOB_CHARS & set(text):
            matches = [(n, n) for n in sorted(fnmatch.filter(names, text))]
            files = sorted(
                f for f in glob.glob(text, root_dir=self.folder) if (self.folder / f).is_file()
            )
            matches += [(str((self.folder / f).resolve()), f) for f in files]
            if not matches:
                self.add(
                    key,
                    f"{text!r} matches no catalogue map and no file in {self.folder}; "
                    "`study maps list` lists the catalogue",
                )
            return matches
        path = self.folder / text
        if path.is_file():
            return [(str(path.resolve()), text)]
        close = difflib.get_close_matches(text, names, n=3)
        hint = (
            f"did you mean {' or '.join(map(repr, close))}?"
            if close
            else f"catalogue maps: {', '.join(names)}"
        )
        self.add(key, f"{text!r} is not a catalogue map or file (looked for {path}); {hint}")
        return []

    def queries(self, raw: Any, seed: int) -> QuerySettings:
        if raw is _MISSING:
            return QuerySettings()
        data = self.mapping(raw, "queries", QUERY_KINDS, "a mapping of " + ", ".join(QUERY_KINDS))
        if data is None:
            return QuerySettings()
        own = data.get("map", False)
        if not isinstance(own, bool):
            self.add("queries.map", f"expected true or false, got {own!r}")
            own = False
        scen = None
        if "scen" in data:
            scen = self.scen(data["scen"], seed)
        pairs = self.pairs(data["pairs"]) if "pairs" in data else ()
        random = self.random(data["random"], seed) if "random" in data else None
        if not own and not {"scen", "pairs", "random"} & set(data):
            self.add("queries", "selects no query; give map: true, scen, pairs or random")
        return QuerySettings(own=own, scen=scen, pairs=pairs, random=random)

    def scen(self, raw: Any, seed: int) -> ScenSample | None:
        data = self.mapping(raw, "queries.scen", ("sample", "seed"), "{sample: N, seed: S}")
        if data is None:
            return None
        if "sample" not in data:
            self.add("queries.scen.sample", "missing; how many .scen queries to take per map")
        sample = self.integer(data, "sample", low=1, default=1, where="queries.scen.sample")
        sample_seed = self.integer(data, "seed", low=0, default=seed, where="queries.scen.seed")
        return ScenSample(sample, sample_seed)

    def pairs(self, raw: Any) -> tuple[QueryPair, ...]:
        if not isinstance(raw, list) or not raw:
            self.add("queries.pairs", f"expected a list of {{id, start, goal}}, got {raw!r}")
            return ()
        result = []
        ids: set[Any] = set()
        for index, item in enumerate(raw):
            key = f"queries.pairs[{index}]"
            data = self.mapping(item, key, ("id", "start", "goal"), "a mapping {id, start, goal}")
            if data is None:
                continue
            missing = [k for k in ("id", "start", "goal") if k not in data]
            if missing:
                self.add(key, f"missing {', '.join(missing)}")
                continue
            query_id = data["id"]
            if not _is_name(query_id):
                self.add(
                    f"{key}.id",
                    f"expected a name of the characters {NAME_PATTERN}, got {query_id!r}",
                )
                continue
            if query_id in ids:
                self.add(f"{key}.id", f"{query_id!r} is used by an earlier pair")
            ids.add(query_id)
            cells = [self.cell(data[k], f"{key}.{k}") for k in ("start", "goal")]
            if None not in cells:
                result.append(QueryPair(query_id, cells[0], cells[1]))
        return tuple(result)

    def cell(self, raw: Any, key: str) -> tuple[int, int] | None:
        if isinstance(raw, list) and len(raw) == 2 and all(_is_int(v) and v >= 0 for v in raw):
            return (raw[0], raw[1])
        self.add(key, f"expected a cell [x, y] of whole numbers >= 0, got {raw!r}")
        return None

    def random(self, raw: Any, seed: int) -> RandomQueries | None:
        valid = ("count", "seed", *MIN_DISTANCE_KEYS)
        data = self.mapping(raw, "queries.random", valid, "{count: N, seed: S, min_distance_...}")
        if data is None:
            return None
        if "count" not in data:
            self.add("queries.random.count", "missing; how many random queries per map")
        given = [k for k in MIN_DISTANCE_KEYS if k in data]
        if len(given) > 1:
            self.add("queries.random", f"give one of {', '.join(given)}, not several")
        where = "queries.random."
        return RandomQueries(
            count=self.integer(data, "count", low=1, default=1, where=where + "count"),
            seed=self.integer(data, "seed", low=0, default=seed, where=where + "seed"),
            min_distance_cells=self.number(
                data,
                "min_distance_cells",
                at_least=0.0,
                default=None,
                where=where + "min_distance_cells",
            ),
            min_distance_m=self.number(
                data, "min_distance_m", above=0.0, default=None, where=where + "min_distance_m"
            ),
            min_distance_fraction=self.number(
                data,
                "min_distance_fraction",
                above=0.0,
                at_most=1.0,
                default=None,
                where=where + "min_distance_fraction",
            ),
        )

    def planners(
        self, raw: Any, movement: str, safety: SafetySettings
    ) -> tuple[PlannerConfig, ...]:
        if raw is _MISSING:
            return ()
        if not isinstance(raw, dict) or not raw:
            self.add(
                "planners",
                "expected a non-empty mapping of configuration name -> {planner: NAME, "
                f"<parameter>: value, ...}}, got {raw!r}; planners: {', '.join(planner_names())}",
            )
            return ()
        configs = []
        for name, body in raw.items():
            config = self.planner(name, body, movement, safety)
            if config is not None:
                configs.append(config)
        return tuple(configs)

    def planner(
        self, name: Any, body: Any, movement: str, safety: SafetySettings
    ) -> PlannerConfig | None:
        key = f"planners.{name}"
        valid = planner_names()
        if not isinstance(name, str) or not set(name) <= _NAME_CHARS | {"+"}:
            self.add(key, f"a configuration name must be of the characters {CONFIG_NAME_PATTERN}")
            return None
        if not isinstance(body, dict):
            self.add(
                key, f"expected a mapping {{planner: NAME, <parameter>: value, ...}}, got {body!r}"
            )
            return None
        planner = body.get("planner", _MISSING)
        if planner is _MISSING or planner not in valid:
            what = "missing" if planner is _MISSING else f"unknown planner {planner!r}"
            hint = ""
            if planner is not _MISSING:
                # OMPL's planners are named with a prefix: "rrt" is meant as "ompl-rrt".
                prefixed = f"ompl-{planner}"
                hint = f" (did you mean {prefixed!r}?)" if prefixed in valid else ""
                hint = hint or _suggest(planner, valid)
            self.add(f"{key}.planner", f"{what}{hint}; valid planners: {', '.join(valid)}")
            return None
        if planner in PLANNERS:
            resolve = PLANNERS[planner].resolve
            param_names = PLANNERS[planner].param_names
        else:
            resolve = BASELINES[planner].resolve
            param_names = tuple(p.name for p in BASELINES[planner].params)
        params = {}
        valid_params = True
        for param, value in body.items():
            if param == "planner":
                continue
            if param == "movement":
                self.add(
                    f"{key}.movement",
                    "the movement model is the experiment's (top-level movement), the same "
                    "for every planner so that their costs are comparable; remove it here",
                )
                valid_params = False
                continue
            try:
                # One parameter at a time, so that every bad one is reported.
                params[param] = resolve({param: value})[param]
            except PlannerConfigError as exc:
                hint = "" if param in param_names else _suggest(param, param_names)
                self.add(f"{key}.{param}", f"{exc}{hint}")
                valid_params = False
        if not valid_params:
            return None
        problem = _costs_problem(planner, params, movement, safety)
        if problem:
            self.add(key, problem)
            return None
        return PlannerConfig(name, planner, params)

    def metrics(self, raw: Any) -> tuple[str, ...]:
        if raw is _MISSING:
            return ()
        if not isinstance(raw, list) or not raw:
            self.add(
                "metrics",
                f"expected a non-empty list of metric names (omit it for all), got {raw!r}; "
                f"metrics: {', '.join(METRIC_NAMES)}",
            )
            return ()
        for index, name in enumerate(raw):
            if name not in METRIC_NAMES:
                self.add(
                    f"metrics[{index}]",
                    f"unknown metric {name!r}{_suggest(name, METRIC_NAMES)}; metrics: "
                    + ", ".join(METRIC_NAMES),
                )
            elif raw.index(name) != index:
                self.add(f"metrics[{index}]", f"{name!r} is listed twice")
        return tuple(raw)


# -- helpers ---------------------------------------------------------------------------------
def _with_experiment_values(
    planner: str,
    params: Mapping[str, Any],
    movement: str,
    safety: SafetySettings,
    cells: int,
) -> dict[str, Any]:
    """A configuration's parameters plus the experiment's movement and safety defaults."""
    names = set(PLANNERS[planner].param_names) if planner in PLANNERS else set()
    result = dict(params)
    if "movement" in names:
        result["movement"] = movement
    if "safety_distance" in names and not {"safety_distance", "safety_distance_m"} & set(params):
        result["safety_distance"] = cells
    if "d" in names:
        result.setdefault("d", safety.d)
    if "penalty" in names:
        result.setdefault("penalty", safety.penalty)
    return result


def _costs_problem(
    planner: str, params: Mapping[str, Any], movement: str, safety: SafetySettings
) -> str | None:
    """What is wrong with a configuration's safety costs (such as penalty "cost" with JPS)."""
    spec = PLANNERS.get(planner)
    if spec is None or spec.costs is None:
        return None
    full = _with_experiment_values(planner, params, movement, safety, safety.distance_cells or 1)
    try:
        # A tiny map is enough: the combinations a planner refuses do not depend on the map.
        spec.costs(GridMap(np.zeros((3, 3), dtype=bool)), spec.resolve(full))
    except PlannerConfigError as exc:
        if "penalty" not in params:
            return f"{exc} (its penalty is the experiment's safety.penalty; set penalty here)"
        return str(exc)
    return None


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


def _random_pairs(
    grid: GridMap, count: int, seed: int, label: str, min_cells: float, movement: str
) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """Up to ``count`` distinct connected pairs of free cells at least ``min_cells`` apart.

    Each draw takes a free cell uniformly, then a cell of its connected component uniformly;
    draws too close together, or repeating a pair (in either direction), are rejected.
    """
    free = ~np.asarray(grid.occupancy, dtype=bool)
    # Without corner cutting a diagonal needs both side cells free, so 4-connectivity decides.
    structure = np.ones((3, 3), dtype=bool) if movement == "8-corner-cutting" else None
    labels, _ = ndimage.label(free, structure=structure)
    ys, xs = np.nonzero(free)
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
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "big")


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _is_name(value: Any) -> bool:
    return isinstance(value, str) and bool(value) and set(value) <= _NAME_CHARS


def _suggest(value: Any, valid: Iterable[str]) -> str:
    close = difflib.get_close_matches(str(value), list(valid), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""
