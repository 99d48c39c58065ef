"""Reading an experiment file: safe YAML, every key checked, every problem reported at once."""

from __future__ import annotations

import difflib
import fnmatch
import glob
import hashlib
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

import maps
from maps.grid import GridMap
from maps.yamlfile import BoundedSafeLoader, short_repr
from planners.errors import PlannerConfigError
from planners.grid.movement import DEFAULT_MOVEMENT, MOVEMENTS
from planners.lookup import planner_names, planner_spec, with_movement
from planners.params import MapLengthError
from planners.registry import PLANNERS
from study.experiment.episodes import parse_episodes
from study.experiment.errors import ExperimentError
from study.experiment.expand import _is_int, _with_experiment_values
from study.experiment.spec import (
    _NAME_CHARS,
    _UNIT_DEFAULTS,
    CONFIG_NAME_PATTERN,
    METRIC_NAMES,
    MIN_DISTANCE_KEYS,
    NAME_PATTERN,
    PENALTIES,
    QUERY_KINDS,
    ROBOT_KEYS,
    SAFETY_KEYS,
    TOP_LEVEL_KEYS,
    Experiment,
    MapRef,
    QueryPair,
    QuerySettings,
    RandomQueries,
    RobotSettings,
    SafetySettings,
    ScenSample,
)
from study.robot.body import DRIVES, LIMIT_NAMES, Footprint, Limits, RobotError
from study.units import (
    DEFAULT_SAFETY_DISTANCE_CELLS,
    DEFAULT_SAFETY_FACTOR,
    PlannerConfig,
)

EXPERIMENTS_DIR = Path(__file__).parent


# An experiment file is a few kilobytes; anything this large is a wrong file.
MAX_EXPERIMENT_BYTES = 2**20

# A run's time limit: at most a day. OMPL's deadline overflows its clock on far larger ones
# (RRT* with 1e10 s stops after milliseconds) while the unit's own deadline becomes infinite.
MAX_TIME_LIMIT_S = 86_400.0

# Random queries per map: each is a unit, and drawing them takes RANDOM_TRIES_PER_QUERY
# candidate pairs each, all at once (so that a seed always gives the same queries).
MAX_RANDOM_QUERIES = 10_000

# Whole numbers in an experiment are seeds, counts and cells, all within 64 bits; a longer one
# (a hexadecimal literal of thousands of digits) could not even be printed in a message.
MAX_INT_BITS = 64


_GLOB_CHARS = frozenset("*?[")

# The most characters of a user's key or text that a message repeats.
_SHOWN_CHARS = 80


_MISSING = object()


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
    except ValueError as exc:  # a value PyYAML's constructors cannot make, such as 2020-13-01
        raise ExperimentError(path, [f"invalid YAML: a value cannot be read ({exc})"]) from None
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


class _UniqueKeyLoader(BoundedSafeLoader):
    """The bounded safe loader (no alias bombs), refusing a key repeated in one mapping (PyYAML
    keeps the last one, which would silently drop a planner configuration) and a whole number
    longer than :data:`MAX_INT_BITS`."""

    def construct_yaml_int(self, node):
        value = super().construct_yaml_int(node)
        if abs(value).bit_length() > MAX_INT_BITS:
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"a whole number of {len(node.value):,} characters is larger than "
                f"2**{MAX_INT_BITS}",
                node.start_mark,
            )
        return value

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
                    f"key {short_repr(key)} appears twice",
                    key_node.start_mark,
                )
            seen.add(key)
        return super().construct_mapping(node, deep)


_UniqueKeyLoader.add_constructor("tag:yaml.org,2002:int", _UniqueKeyLoader.construct_yaml_int)


class _Parser:
    """Builds an :class:`Experiment` from parsed YAML, collecting every problem on the way."""

    def __init__(self, path: Path):
        self.path = path
        self.folder = path.parent
        self.problems: list[str] = []

    def add(self, key: str, text: str) -> None:
        self.problems.append(f"{_cut(key)}: {text}")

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
            self.add(
                "name", f"expected a name of the characters {NAME_PATTERN}, got {short_repr(name)}"
            )
        description = raw.get("description", "")
        if not isinstance(description, str):
            self.add("description", f"expected text, got {short_repr(description)}")
        seed = self.integer(raw, "seed", low=0, default=0)
        movement = raw.get("movement", DEFAULT_MOVEMENT)
        # YAML reads `movement: 8` as a number; the models are named by strings.
        if _is_int(movement):
            movement = str(movement)
        if movement not in MOVEMENTS:
            self.add(
                "movement",
                f"unknown movement {short_repr(movement)}; valid: {', '.join(MOVEMENTS)}",
            )
            movement = DEFAULT_MOVEMENT
        runs = self.integer(raw, "runs", low=1, default=_UNIT_DEFAULTS["runs"])
        time_limit_s = self.number(
            raw,
            "time_limit_s",
            above=0.0,
            at_most=MAX_TIME_LIMIT_S,
            default=_UNIT_DEFAULTS["time_limit_s"],
        )
        memory_limit_mb = self.number(
            raw, "memory_limit_mb", above=0.0, default=_UNIT_DEFAULTS["memory_limit_mb"]
        )
        simplify = raw.get("simplify", _UNIT_DEFAULTS["simplify"])
        if not isinstance(simplify, bool):
            self.add("simplify", f"expected true or false, got {short_repr(simplify)}")
        resolution_m = self.number(raw, "resolution_m", above=0.0, default=None)
        safety = self.safety(raw.get("safety", {}))
        robot = self.robot(raw.get("robot", _MISSING))
        map_refs = self.maps(raw.get("maps", _MISSING))
        queries = self.queries(raw.get("queries", _MISSING), seed)
        configs = self.planners(raw.get("planners", _MISSING), movement, safety, robot)
        metrics = self.metrics(raw.get("metrics", _MISSING))
        episodes = None
        if "episodes" in raw:
            episodes = parse_episodes(self, raw["episodes"], map_refs, configs, seed)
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
            robot=robot,
            episodes=episodes,
        )

    # -- scalar checks ----------------------------------------------------------------------
    def integer(
        self,
        data: Mapping,
        key: str,
        *,
        low: int,
        default: Any,
        high: int | None = None,
        where: str = "",
    ) -> Any:
        """``data[key]`` if it is a whole number >= ``low`` (and <= ``high``); else a problem
        and ``default``."""
        value = data.get(key, default)
        if key in data and (
            not _is_int(value) or value < low or (high is not None and value > high)
        ):
            limits = f">= {low}" + ("" if high is None else f" and <= {high:,}")
            self.add(where or key, f"expected a whole number {limits}, got {short_repr(value)}")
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
            self.add(
                where or key,
                f"expected a number {' and '.join(ranges)}, got {short_repr(value)}",
            )
            return default
        return float(value)

    def mapping(self, value: Any, key: str, valid: Sequence[str], what: str) -> dict | None:
        """``value`` if it is a mapping whose keys are all in ``valid``; else problems."""
        if not isinstance(value, dict):
            self.add(key, f"expected {what}, got {short_repr(value)}")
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
            self.add("safety.penalty", f"got {short_repr(penalty)}; valid: {', '.join(PENALTIES)}")
            penalty = "paper"
        return SafetySettings(
            distance_cells=None if metres is not None else cells,
            distance_m=metres,
            d=float(d),
            penalty=penalty,
        )

    def robot(self, raw: Any) -> RobotSettings | None:
        if raw is _MISSING:
            return None
        data = self.mapping(raw, "robot", ROBOT_KEYS, "a mapping of " + ", ".join(ROBOT_KEYS))
        if data is None:
            return None
        footprint, drive, limits = self.body(data)
        if "radius_m" not in data and "footprint_m" not in data:
            self.add("robot.radius_m", "missing (the robot's inscribed radius in metres)")
        derived = None if footprint is None else footprint.inscribed_radius_m
        radius = self.number(data, "radius_m", above=0.0, default=derived, where="robot.radius_m")
        defaults = RobotSettings(radius_m=0.0)
        inflation, scaling = (
            self.number(data, key, above=0.0, default=getattr(defaults, key), where=f"robot.{key}")
            for key in ("inflation_radius_m", "cost_scaling_factor")
        )
        name = data.get("name", "")
        if not isinstance(name, str):
            self.add("robot.name", f"expected text, got {short_repr(name)}")
            name = ""
        turning = None
        if footprint is not None:
            turning = self.number(
                data, "min_turning_radius_m", above=0.0, default=None,
                where="robot.min_turning_radius_m",
            )  # fmt: skip
        if turning is not None and drive != "car-like":
            self.add(
                "robot.min_turning_radius_m",
                f"is a car-like drive's; this robot's drive is {drive} (it turns in place)",
            )
        if radius is None:
            return None
        if footprint is not None and radius > footprint.circumscribed_radius_m:
            self.add(
                "robot.radius_m",
                f"{radius:g} m is more than the footprint reaches from the robot's centre "
                f"({footprint.circumscribed_radius_m:.4g} m)",
            )
            return None
        if inflation < radius:
            self.add(
                "robot.inflation_radius_m",
                f"{inflation:g} m is below the robot's radius_m {radius:g} m: the inflation "
                "must reach at least the robot's radius",
            )
            return None
        return RobotSettings(
            radius_m=radius,
            name=name,
            inflation_radius_m=inflation,
            cost_scaling_factor=scaling,
            footprint=footprint,
            drive=drive,
            limits=limits,
            min_turning_radius_m=turning,
        )

    def body(self, data: Mapping) -> tuple[Footprint | None, str, Limits | None]:
        """The robot's footprint, drive and limits; the drive and limits need a footprint."""
        footprint = None
        if "footprint_m" in data:
            try:
                footprint = Footprint(data["footprint_m"])
            except RobotError as exc:
                self.add("robot.footprint_m", str(exc))
        else:
            for key in ("drive", "limits", "min_turning_radius_m"):
                if key in data:
                    self.add(
                        f"robot.{key}",
                        "needs robot.footprint_m: the drive and limits are of the robot's body "
                        "(without a footprint the robot is the disc of radius_m)",
                    )
        drive = data.get("drive", "differential")
        if drive not in DRIVES:
            valid = ", ".join(DRIVES)
            self.add("robot.drive", f"unknown drive {short_repr(drive)}; valid: {valid}")
            drive = "differential"
        limits = None
        if "limits" in data:
            what = "a mapping of " + ", ".join(LIMIT_NAMES)
            raw = self.mapping(data["limits"], "robot.limits", LIMIT_NAMES, what)
            if raw is not None:
                missing = [k for k in LIMIT_NAMES if k not in raw]
                if missing:
                    self.add("robot.limits", f"missing {', '.join(missing)}")
                values = [
                    self.number(raw, k, above=0.0, default=None, where=f"robot.limits.{k}")
                    for k in LIMIT_NAMES
                ]
                if None not in values:
                    limits = Limits(*values)
        return footprint, drive, limits

    def maps(self, raw: Any) -> tuple[MapRef, ...]:
        if raw is _MISSING:
            return ()
        if not isinstance(raw, list) or not raw:
            self.add(
                "maps",
                "expected a non-empty list of catalogue names, globs or map files, got "
                + short_repr(raw),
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
                    f"{{map: NAME, options: {{...}}}}, got {short_repr(item)}",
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
            self.add(key, f"expected a mapping of maps.load options, got {short_repr(raw)}")
            return ()
        good = []
        for k, v in raw.items():
            if not isinstance(k, str) or not (v is None or isinstance(v, (str, int, float, bool))):
                self.add(f"{key}.{k}", f"expected a name and a plain value, got {short_repr(v)}")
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
                    f"{short_repr(text)} matches no catalogue map and no file in {self.folder}; "
                    "`study maps list` lists the catalogue",
                )
            return matches
        path = self.folder / text
        if path.is_file():
            return [(str(path.resolve()), text)]
        close = _close_matches(text, names, 3)
        hint = (
            f"did you mean {' or '.join(map(repr, close))}?"
            if close
            else f"catalogue maps: {', '.join(names)}"
        )
        self.add(
            key,
            f"{short_repr(text)} is not a catalogue map or file (looked for {_cut(str(path))}); "
            + hint,
        )
        return []

    def queries(self, raw: Any, seed: int) -> QuerySettings:
        if raw is _MISSING:
            return QuerySettings()
        data = self.mapping(raw, "queries", QUERY_KINDS, "a mapping of " + ", ".join(QUERY_KINDS))
        if data is None:
            return QuerySettings()
        own = data.get("map", False)
        if not isinstance(own, bool):
            self.add("queries.map", f"expected true or false, got {short_repr(own)}")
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
            self.add(
                "queries.pairs", f"expected a list of {{id, start, goal}}, got {short_repr(raw)}"
            )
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
                    f"expected a name of the characters {NAME_PATTERN}, got {short_repr(query_id)}",
                )
                continue
            if query_id in ids:
                self.add(f"{key}.id", f"{short_repr(query_id)} is used by an earlier pair")
            ids.add(query_id)
            cells = [self.cell(data[k], f"{key}.{k}") for k in ("start", "goal")]
            if None not in cells:
                result.append(QueryPair(query_id, cells[0], cells[1]))
        return tuple(result)

    def cell(self, raw: Any, key: str) -> tuple[int, int] | None:
        if isinstance(raw, list) and len(raw) == 2 and all(_is_int(v) and v >= 0 for v in raw):
            return (raw[0], raw[1])
        self.add(key, f"expected a cell [x, y] of whole numbers >= 0, got {short_repr(raw)}")
        return None

    def random(self, raw: Any, seed: int) -> RandomQueries | None:
        valid = ("count", "seed", *MIN_DISTANCE_KEYS, "clearance_m")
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
            count=self.integer(
                data, "count", low=1, high=MAX_RANDOM_QUERIES, default=1, where=where + "count"
            ),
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
            clearance_m=self.number(
                data, "clearance_m", above=0.0, default=None, where=where + "clearance_m"
            ),
        )

    def planners(
        self, raw: Any, movement: str, safety: SafetySettings, robot: RobotSettings | None
    ) -> tuple[PlannerConfig, ...]:
        if raw is _MISSING:
            return ()
        if not isinstance(raw, dict) or not raw:
            self.add(
                "planners",
                "expected a non-empty mapping of configuration name -> {planner: NAME, "
                f"<parameter>: value, ...}}, got {short_repr(raw)}; planners: "
                + ", ".join(planner_names()),
            )
            return ()
        configs = []
        for name, body in raw.items():
            config = self.planner(name, body, movement, safety, robot)
            if config is not None:
                configs.append(config)
        return tuple(configs)

    def planner(
        self,
        name: Any,
        body: Any,
        movement: str,
        safety: SafetySettings,
        robot: RobotSettings | None,
    ) -> PlannerConfig | None:
        key = f"planners.{name}"
        valid = planner_names()
        if not isinstance(name, str) or not set(name) <= _NAME_CHARS | {"+"}:
            self.add(key, f"a configuration name must be of the characters {CONFIG_NAME_PATTERN}")
            return None
        if not isinstance(body, dict):
            self.add(
                key,
                "expected a mapping {planner: NAME, <parameter>: value, ...}, got "
                + short_repr(body),
            )
            return None
        planner = body.get("planner", _MISSING)
        if planner is _MISSING or planner not in valid:
            what = "missing" if planner is _MISSING else f"unknown planner {short_repr(planner)}"
            hint = ""
            if isinstance(planner, str):
                # OMPL's planners are named with a prefix: "rrt" is meant as "ompl-rrt".
                prefixed = f"ompl-{planner}"
                hint = f" (did you mean {prefixed!r}?)" if prefixed in valid else ""
                hint = hint or _suggest(planner, valid)
            self.add(f"{key}.planner", f"{what}{hint}; valid planners: {', '.join(valid)}")
            return None
        resolve = planner_spec(planner).resolve
        param_names = planner_spec(planner).param_names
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
        problem = _costs_problem(planner, params, movement, safety, robot)
        if problem:
            self.add(key, problem)
            return None
        if getattr(planner_spec(planner), "needs_footprint", False) and (
            robot is None or robot.footprint is None
        ):
            self.add(
                key,
                f"planner {planner!r} plans the robot's body in SE(2): it needs robot.footprint_m",
            )
            return None
        return PlannerConfig(name, planner, params)

    def metrics(self, raw: Any) -> tuple[str, ...]:
        if raw is _MISSING:
            return ()
        if not isinstance(raw, list) or not raw:
            self.add(
                "metrics",
                "expected a non-empty list of metric names (omit it for all), got "
                f"{short_repr(raw)}; "
                f"metrics: {', '.join(METRIC_NAMES)}",
            )
            return ()
        for index, name in enumerate(raw):
            if name not in METRIC_NAMES:
                self.add(
                    f"metrics[{index}]",
                    f"unknown metric {short_repr(name)}{_suggest(name, METRIC_NAMES)}; metrics: "
                    + ", ".join(METRIC_NAMES),
                )
            elif raw.index(name) != index:
                self.add(f"metrics[{index}]", f"{short_repr(name)} is listed twice")
        return tuple(raw)


def _costs_problem(
    planner: str,
    params: Mapping[str, Any],
    movement: str,
    safety: SafetySettings,
    robot: RobotSettings | None,
) -> str | None:
    """What is wrong with a configuration's safety costs (such as penalty "cost" with JPS, or
    an inflation radius below the robot's)."""
    spec = PLANNERS.get(planner)
    if spec is None or spec.costs is None:
        return None
    full = _with_experiment_values(planner, params, safety, safety.distance_cells or 1, robot)
    try:
        full = with_movement(planner, full, movement)
        # A tiny map is enough: the combinations a planner refuses do not depend on the map.
        spec.costs(GridMap(np.zeros((3, 3), dtype=bool)), spec.resolve(full))
    except MapLengthError:
        # Checked after those combinations, before anything is made: a length too long for
        # the tiny map is checked on each of the experiment's maps (study.experiment.expand).
        return None
    except PlannerConfigError as exc:
        if "penalty" not in params:
            return f"{exc} (its penalty is the experiment's safety.penalty; set penalty here)"
        return str(exc)
    return None


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _is_name(value: Any) -> bool:
    return isinstance(value, str) and bool(value) and set(value) <= _NAME_CHARS


def _suggest(value: Any, valid: Iterable[str]) -> str:
    close = _close_matches(value, valid, 1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _close_matches(value: Any, valid: Iterable[str], n: int) -> list[str]:
    """Up to ``n`` names of ``valid`` close to ``value``: none for anything but a short text
    (difflib's work grows with the text, and a long one is close to no name)."""
    if not isinstance(value, str) or len(value) > _SHOWN_CHARS:
        return []
    return difflib.get_close_matches(value, list(valid), n=n)


def _cut(text: str) -> str:
    """``text`` cut to :data:`_SHOWN_CHARS` characters: a key or path written by the user,
    shown before a problem."""
    return text if len(text) <= _SHOWN_CHARS else text[: _SHOWN_CHARS - 3] + "..."
