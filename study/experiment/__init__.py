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
    robot:                       # optional: the robot the Nav2 planners and the report use
      name: Pudu BellaBot        # text, for the report
      radius_m: 0.27             # inscribed radius (m); optional with a footprint (derived)
      inflation_radius_m: 0.55   # Nav2's inflation (default 0.55 m), >= radius_m
      cost_scaling_factor: 10    # Nav2's decay per metre (default 10)
      footprint_m: [[0.28, 0.27], [-0.28, 0.27], [-0.28, -0.27], [0.28, -0.27]]
      drive: differential        # "differential" (default; turns in place) or "car-like"
      limits: {max_speed_mps: 1.2, max_acceleration_mps2: 0.5, max_angular_speed_radps: 1,
               max_angular_acceleration_radps2: 1, max_lateral_acceleration_mps2: 0.5}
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
* A ``robot`` without ``footprint_m`` is a disc of ``radius_m`` (``drive`` and ``limits``
  need a footprint). A footprint is a simple polygon in metres in the robot's frame (``x``
  forward), at least 3 corners, with the point it turns about, ``(0, 0)``, inside; without
  ``radius_m`` the radius is its inscribed one, and a given ``radius_m`` (what the Nav2
  planners inflate by) may not exceed the footprint's reach. ``limits`` gives all five values
  or none (:mod:`study.robot`).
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

from study.experiment.errors import ExperimentError
from study.experiment.parse import EXPERIMENTS_DIR, load_experiment, shipped_experiments
from study.experiment.spec import METRIC_NAMES, Experiment

__all__ = [
    "EXPERIMENTS_DIR",
    "METRIC_NAMES",
    "Experiment",
    "ExperimentError",
    "load_experiment",
    "shipped_experiments",
]
