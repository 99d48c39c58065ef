"""Units of work: one (map, query) with every planner configuration of an experiment.

A :class:`Unit` is a plain, picklable description — no OMPL object, no array — so that it can
be sent to a worker process or a Dask worker, which builds everything from it. Its
:meth:`Unit.key` is a stable hash of that description: the same unit has the same key in every
process and on every machine, which is what makes resuming a study exact.

>>> unit = Unit(
...     experiment="demo",
...     map="paper-10x10",
...     query_id="paper",
...     start=(0, 9),
...     goal=(9, 0),
...     planners=(PlannerConfig("astar", "astar"),),
...     seed=1,
... )
>>> len(unit.key()), unit.key() == Unit(**unit.describe_kwargs()).key()
(16, True)
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from typing import Any

Cell = tuple[int, int]

# Metric safety settings a unit records and its path metrics use (planner parameters of the
# same names, where a planner has them, are set from these unless a configuration overrides).
DEFAULT_SAFETY_DISTANCE_CELLS = 1
DEFAULT_SAFETY_FACTOR = 5.0


def _frozen_params(params: Any) -> tuple[tuple[str, Any], ...]:
    items = params.items() if hasattr(params, "items") else params
    return tuple(sorted((str(k), v) for k, v in items))


@dataclass(frozen=True)
class PlannerConfig:
    """A named planner configuration: a registry name and its parameters.

    Parameters
    ----------
    name : str
        The configuration's name; OMPL records runs under it, so it is unique in a unit.
    planner : str
        A grid planner (``planners.PLANNERS``) or an OMPL baseline (``ompl-rrtstar`` …).
    params : mapping or tuple of (key, value)
        The planner's parameters; stored sorted, so that equal configurations hash alike.
    """

    name: str
    planner: str
    params: tuple[tuple[str, Any], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "params", _frozen_params(self.params))

    @property
    def param_dict(self) -> dict[str, Any]:
        """The parameters as a dictionary."""
        return dict(self.params)


@dataclass(frozen=True)
class Unit:
    """One Benchmark: a query on a map, run by every planner configuration.

    Parameters
    ----------
    experiment : str
        The experiment's name (the OMPL experiment is named ``<experiment>/<map>/<query_id>``).
    map : str
        A catalogue name or a map file path.
    query_id : str
        The query's name within the map (unique per map in an experiment).
    start, goal : tuple of int
        Cells ``(x, y)``.
    planners : tuple of PlannerConfig
        Every configuration to run, in order.
    seed : int
        OMPL's random seed, set first in the worker process.
    map_options : mapping or tuple of (key, value)
        Options for :func:`maps.load` (such as an Open-RMF level).
    resolution_m : float or None
        If given, the map is resampled to this resolution (``GridMap.at_resolution``).
    runs : int
        Runs per planner (OMPL's ``runCount``); deterministic planners' repeats are timing
        samples of one query.
    time_limit_s, memory_limit_mb : float
        OMPL's limits per run.
    movement : str
        The movement model, shared by every grid planner and the exact motion validator.
    safety_distance_cells : int
        The safety distance of the path metrics (unsafe samples, safety cost).
    safety_factor : float
        The paper's ``d`` for the safety cost metric.
    simplify : bool
        Whether OMPL also simplifies each solution (its ``simplified *`` columns); off by
        default, because the simplifier turns a grid path into a different path.
    reference_length : float or None
        A known optimal length in cells (a Moving AI ``.scen`` query's), recorded with the runs.
    metrics : tuple of str
        The path metrics to record (:class:`study.metrics.PathMetrics` field names); empty
        records them all.
    """

    experiment: str
    map: str
    query_id: str
    start: Cell
    goal: Cell
    planners: tuple[PlannerConfig, ...]
    seed: int
    map_options: tuple[tuple[str, Any], ...] = ()
    resolution_m: float | None = None
    runs: int = 1
    time_limit_s: float = 10.0
    memory_limit_mb: float = 4096.0
    movement: str = "8"
    safety_distance_cells: int = DEFAULT_SAFETY_DISTANCE_CELLS
    safety_factor: float = DEFAULT_SAFETY_FACTOR
    simplify: bool = False
    reference_length: float | None = None
    metrics: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", tuple(int(v) for v in self.start))
        object.__setattr__(self, "goal", tuple(int(v) for v in self.goal))
        object.__setattr__(self, "planners", tuple(self.planners))
        object.__setattr__(self, "metrics", tuple(self.metrics))
        object.__setattr__(self, "map_options", _frozen_params(self.map_options))

    @property
    def benchmark_name(self) -> str:
        """The OMPL experiment name: ``<experiment>/<map>/<query_id>``."""
        return f"{self.experiment}/{self.map}/{self.query_id}"

    def describe(self) -> dict[str, Any]:
        """The unit as plain JSON-ready data (the input of :meth:`key`)."""
        data = asdict(self)
        data["planners"] = [
            {"name": p.name, "planner": p.planner, "params": dict(p.params)} for p in self.planners
        ]
        data["map_options"] = dict(self.map_options)
        return data

    def describe_kwargs(self) -> dict[str, Any]:
        """Keyword arguments that rebuild an equal unit (``Unit(**u.describe_kwargs())``)."""
        data = self.describe()
        data["planners"] = tuple(
            PlannerConfig(p["name"], p["planner"], p["params"]) for p in data["planners"]
        )
        return data

    def key(self) -> str:
        """A stable 16-hex-digit hash of the description."""
        text = json.dumps(self.describe(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def derive_seed(base_seed: int, *parts: Any) -> int:
    """A seed in ``[1, 2**31)`` for one unit, from the experiment's seed and the unit's identity.

    Stable across processes and machines (unlike ``hash()``), and never 0, which OMPL would
    replace by a time-based seed.

    >>> derive_seed(7, "paper-10x10", "paper") == derive_seed(7, "paper-10x10", "paper")
    True
    """
    text = json.dumps([int(base_seed), *map(str, parts)])
    value = int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "big")
    return 1 + value % (2**31 - 1)
