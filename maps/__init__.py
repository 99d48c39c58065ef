"""Occupancy-grid maps: the immutable :class:`GridMap`, one loader per format, and the catalogue.

>>> import maps
>>> grid = maps.load("paper-20x20")
>>> grid.shape, grid.resolution_m
((20, 20), 0.5)
"""

from maps.catalog import CatalogEntry, catalog, catalog_names, entry, load
from maps.errors import MapFormatError
from maps.grid import GridMap, Provenance
from maps.limits import MapTooLargeError
from maps.movingai import Scenario, load_movingai_map, load_scenarios, write_movingai_map

__all__ = [
    "CatalogEntry",
    "GridMap",
    "MapFormatError",
    "MapTooLargeError",
    "Provenance",
    "Scenario",
    "catalog",
    "catalog_names",
    "entry",
    "load",
    "load_movingai_map",
    "load_scenarios",
    "write_movingai_map",
]
