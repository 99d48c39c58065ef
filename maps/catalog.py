"""The catalogue of shipped maps, and loading any map by catalogue name or file path.

Shipped data lives in ``maps/data/`` (installed with the package); ``maps/data/MANIFEST.csv``
gives each file's source repository, commit, SHA-256 and licence, and ``maps/data/SOURCES.md``
describes the sets.
"""

from __future__ import annotations

import functools
import inspect
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from maps.errors import MapFormatError
from maps.grid import GridMap
from maps.movingai import Scenario
from maps.yamlfile import short_list, short_repr

DATA_DIR = Path(__file__).resolve().parent / "data"

MOVINGAI_LICENCE = "ODC-By, attribute the Moving AI Lab; from the hog2 repository (MIT)"
IMAGE_SUFFIXES = (".png", ".pgm", ".bmp", ".tif", ".tiff", ".jpg", ".jpeg")

# Description and licence of the non-Moving-AI maps, by catalogue name.
_ROS_MAPS = {
    "aws-hospital": ("ros/aws_hospital/hospital.yaml", "AWS RoboMaker hospital world", "MIT-0"),
    "aws-small-house": ("ros/aws_small_house/map.yaml", "AWS RoboMaker small house", "MIT-0"),
    "aws-bookstore": ("ros/aws_bookstore/map.yaml", "AWS RoboMaker bookstore", "MIT-0"),
    "willow-garage": (
        "ros/willow_garage/willow-2010-02-18-0.10.yaml",
        "Willow Garage office (turtlebot_navigation)",
        "BSD",
    ),
    "nav2-tb3-sandbox": (
        "ros/nav2_bringup/tb3_sandbox.yaml",
        "Nav2 TurtleBot3 sandbox",
        "Apache-2.0",
    ),
    "nav2-depot": ("ros/nav2_bringup/depot.yaml", "Nav2 depot", "Apache-2.0"),
    "nav2-warehouse": ("ros/nav2_bringup/warehouse.yaml", "Nav2 warehouse", "Apache-2.0"),
}
_HOTEL_LEVELS = {
    "L1": "lobby and restaurant",
    "L2": "guest floor",
    "L3": "guest floor",
}
# Grid resolution at which the hotel's walls are rasterised for the catalogue: that of the ROS maps.
HOTEL_RESOLUTION_M = 0.05


@dataclass(frozen=True)
class CatalogEntry:
    """A named map shipped with the project.

    Attributes
    ----------
    name : str
        The catalogue name accepted by :func:`load`.
    family : str
        ``"paper"``, ``"movingai"``, ``"ros"`` or ``"rmf"``.
    path : Path
        The map file.
    description : str
        What the map shows.
    licence : str
        The data's licence.
    scenario_path : Path or None
        The file its queries come from (a ``.scen`` file, or the paper map's own YAML).
    options : Mapping
        Loader options this entry always uses (such as the hotel level).
    """

    name: str
    family: str
    path: Path
    description: str
    licence: str
    scenario_path: Path | None = None
    options: Mapping[str, Any] = field(default_factory=dict)

    def load(self, **options: Any) -> GridMap:
        """Load the map (``options`` override the entry's own)."""
        return load_path(self.path, **{"name": self.name, **self.options, **options})

    def queries(self, grid: GridMap | None = None) -> list[Scenario]:
        """The entry's queries: its ``.scen`` problems, or the paper map's own query."""
        if self.scenario_path is None:
            return []
        if self.scenario_path.suffix == ".scen":
            from maps.movingai import load_scenarios

            return load_scenarios(self.scenario_path, grid if grid is not None else self.load())
        from maps.gridyaml import load_grid_yaml_queries

        return load_grid_yaml_queries(self.scenario_path)


@functools.cache
def catalog() -> tuple[CatalogEntry, ...]:
    """Every shipped map: the paper's three, Moving AI, ROS and the Open-RMF hotel levels."""
    entries = []
    for path in sorted((DATA_DIR / "paper").glob("paper-*.yaml")):
        entries.append(
            CatalogEntry(
                name=path.stem,
                family="paper",
                path=path,
                description="reconstruction of the paper's map (see the file's header)",
                licence="BSD-3-Clause (this project)",
                scenario_path=path,
            )
        )
    movingai = DATA_DIR / "movingai"
    for path in sorted((movingai / "dao").glob("*.map")):
        entries.append(_movingai_entry(path, path.with_name(path.name + ".scen"), "2D benchmark"))
    for path in sorted((movingai / "mapf" / "maps").glob("*.map")):
        scen = movingai / "mapf" / "scen-even" / f"{path.stem}-even-1.scen"
        entries.append(_movingai_entry(path, scen, "MAPF benchmark"))
    for name, (rel, description, licence) in _ROS_MAPS.items():
        entries.append(CatalogEntry(name, "ros", DATA_DIR / rel, description, licence))
    building = DATA_DIR / "rmf_hotel" / "hotel.building.yaml"
    for level, what in _HOTEL_LEVELS.items():
        entries.append(
            CatalogEntry(
                name=f"rmf-hotel-{level}",
                family="rmf",
                path=building,
                description=f"Open-RMF demo hotel, level {level} ({what}), walls rasterised",
                licence="Apache-2.0",
                options={"level": level, "resolution_m": HOTEL_RESOLUTION_M},
            )
        )
    names = [e.name for e in entries]
    assert len(names) == len(set(names)), "catalogue names must be unique"
    return tuple(entries)


def _movingai_entry(path: Path, scen: Path, kind: str) -> CatalogEntry:
    return CatalogEntry(
        name=path.stem,
        family="movingai",
        path=path,
        description=f"Moving AI {kind} map",
        licence=MOVINGAI_LICENCE,
        scenario_path=scen if scen.is_file() else None,
        options={"licence": MOVINGAI_LICENCE},
    )


def entry(name: str) -> CatalogEntry:
    """The catalogue entry called ``name``.

    Raises
    ------
    KeyError
        If there is none; the message lists the catalogue's names.
    """
    for item in catalog():
        if item.name == name:
            return item
    raise KeyError(
        f"no map called {short_repr(name)} in the catalogue; known: {', '.join(catalog_names())}"
    )


def catalog_names() -> list[str]:
    """The catalogue's names, in catalogue order."""
    return [item.name for item in catalog()]


def load(name_or_path: str | os.PathLike, **options: Any) -> GridMap:
    """Load a map by catalogue name or from a file of any supported format.

    Parameters
    ----------
    name_or_path : str or os.PathLike
        A catalogue name (see :func:`catalog`) or a path: ``.map`` (Moving AI), ``.yaml`` /
        ``.yml`` (ROS ``map_server``, Open-RMF building — pass ``level`` — or a hand-drawn grid
        map, told apart by their keys), an image (needs ``threshold`` and ``resolution_m``) or
        ``.npy`` (needs ``resolution_m``).
    **options
        Passed to the format's loader.

    Raises
    ------
    MapFormatError
        For an unknown name that is not a file either, an unsupported suffix, or anything the
        format's loader rejects.

    Examples
    --------
    >>> load("paper-10x10").shape
    (10, 10)
    """
    text = os.fspath(name_or_path)
    if isinstance(name_or_path, str) and text in catalog_names():
        return _load_entry(text, tuple(sorted(options.items())))
    path = Path(text)
    if not path.exists():
        hint = (
            ""
            if any(c in text for c in "/\\.")
            else f"; catalogue names: {', '.join(catalog_names())}"
        )
        raise MapFormatError(path, f"no such file or catalogue map{hint}")
    return load_path(path, **options)


@functools.lru_cache(maxsize=64)
def _load_entry(name: str, options: tuple[tuple[str, Any], ...]) -> GridMap:
    # Maps are immutable, so a loaded catalogue map can be handed out again.
    return entry(name).load(**dict(options))


def load_path(path: str | os.PathLike, **options: Any) -> GridMap:
    """Load a map file, choosing the loader from its suffix (and, for YAML, its keys)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".map":
        from maps.movingai import load_movingai_map

        return _call(load_movingai_map, path, options)
    if suffix in (".yaml", ".yml"):
        return _load_yaml_map(path, options)
    if suffix == ".npy":
        from maps.arrays import load_npy_map

        _require(path, options, ("resolution_m",))
        return _call(load_npy_map, path, options)
    if suffix in IMAGE_SUFFIXES:
        from maps.arrays import load_image_map

        _require(path, options, ("threshold", "resolution_m"))
        return _call(load_image_map, path, options)
    raise MapFormatError(
        path,
        f"unsupported map suffix {path.suffix!r}; expected .map, .yaml/.yml, .npy or an image "
        f"({', '.join(IMAGE_SUFFIXES)})",
    )


def _load_yaml_map(path: Path, options: dict[str, Any]) -> GridMap:
    from maps.gridyaml import is_grid_yaml, load_grid_yaml
    from maps.rmf import is_rmf_building_yaml, load_rmf_level, rmf_levels
    from maps.ros import is_ros_map_yaml, load_ros_map
    from maps.yamlfile import read_yaml_mapping

    data = read_yaml_mapping(path)
    if is_ros_map_yaml(data):
        return _call(load_ros_map, path, options)
    if is_rmf_building_yaml(data):
        if "level" not in options:
            raise MapFormatError(
                path, f"an Open-RMF building needs a level; levels: {short_list(rmf_levels(path))}"
            )
        return _call(load_rmf_level, path, options)
    if is_grid_yaml(data):
        return _call(load_grid_yaml, path, options)
    raise MapFormatError(
        path,
        "not a map YAML: expected a ROS map_server file (key 'image'), an Open-RMF building "
        "(key 'levels') or a grid map (key 'grid')",
    )


def _call(loader: Callable[..., GridMap], path: Path, options: dict[str, Any]) -> GridMap:
    """Call ``loader(path, **options)``, naming the valid options if one is unknown."""
    accepted = [
        p.name
        for p in list(inspect.signature(loader).parameters.values())[1:]
        if p.kind is p.KEYWORD_ONLY or p.kind is p.POSITIONAL_OR_KEYWORD
    ]
    unknown = sorted(set(options) - set(accepted))
    if unknown:
        raise MapFormatError(
            path,
            f"option {short_repr(unknown[0])} does not apply to this map format; its options: "
            f"{', '.join(accepted)}",
        )
    try:
        return loader(path, **options)
    except ValueError as exc:
        if isinstance(exc, MapFormatError):
            raise
        raise MapFormatError(path, str(exc)) from None


def _require(path: Path, options: Mapping[str, Any], keys: tuple[str, ...]) -> None:
    missing = [k for k in keys if k not in options]
    if missing:
        raise MapFormatError(
            path, f"this format does not say {' or '.join(missing)}; pass it explicitly"
        )
