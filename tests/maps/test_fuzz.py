"""Bounded fuzzing: every loader either returns a valid GridMap or raises MapFormatError."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import maps
from maps import GridMap, MapFormatError
from maps.catalog import DATA_DIR

# Each example writes one small file and parses it (well under a millisecond); a few hundred
# examples per loader cover the header, row and field rules without slowing the suite.
FUZZ = settings(
    max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)

VALID_MAP = (DATA_DIR / "movingai" / "mapf" / "maps" / "maze-32-32-2.map").read_bytes()
VALID_SCEN = (
    b"version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t3.82842712\n1\tm.map\t4\t3\t1\t1\t2\t2\t1.41421\n"
)
VALID_GRID_YAML = (DATA_DIR / "paper" / "paper-10x10.yaml").read_bytes()


def assert_valid(grid: GridMap) -> None:
    assert isinstance(grid, GridMap)
    assert grid.occupancy.dtype == bool and grid.occupancy.ndim == 2
    assert grid.height >= 1 and grid.width >= 1
    assert not grid.occupancy.flags.writeable


def mutate(data: bytes, edits: list[tuple[int, int, bytes]]) -> bytes:
    """Apply (position, delete-count, insertion) edits to ``data``."""
    out = bytearray(data)
    for pos, delete, insert in edits:
        pos %= len(out) + 1
        out[pos : pos + delete] = insert
    return bytes(out)


EDITS = st.lists(
    st.tuples(st.integers(0, 10_000), st.integers(0, 8), st.binary(max_size=6)), max_size=6
)


def load_or_reject(path, **options):
    try:
        grid = maps.load(path, **options)
    except MapFormatError:
        return
    assert_valid(grid)


@FUZZ
@given(data=st.binary(max_size=400))
def test_arbitrary_bytes_as_every_format(tmp_path, data):
    for name, options in (
        ("f.map", {}),
        ("f.yaml", {}),
        ("f.png", {"threshold": 0.5, "resolution_m": 0.05}),
        ("f.pgm", {"threshold": 0.5, "resolution_m": 0.05}),
        ("f.npy", {"resolution_m": 0.05, "threshold": 0.5}),
    ):
        path = tmp_path / name
        path.write_bytes(data)
        load_or_reject(path, **options)


@FUZZ
@given(edits=EDITS)
def test_mutated_movingai_maps(tmp_path, edits):
    path = tmp_path / "m.map"
    path.write_bytes(mutate(VALID_MAP, edits))
    load_or_reject(path)


@FUZZ
@given(edits=EDITS)
def test_mutated_scenarios(tmp_path, edits):
    grid = GridMap(np.zeros((3, 4), bool))
    path = tmp_path / "m.scen"
    path.write_bytes(mutate(VALID_SCEN, edits))
    try:
        scenarios = maps.load_scenarios(path, grid)
    except MapFormatError:
        return
    for sc in scenarios:
        assert grid.in_bounds(*sc.start) and grid.in_bounds(*sc.goal)


@FUZZ
@given(edits=EDITS)
def test_mutated_grid_yaml(tmp_path, edits):
    path = tmp_path / "m.yaml"
    path.write_bytes(mutate(VALID_GRID_YAML, edits))
    load_or_reject(path)


@FUZZ
@given(
    shape=st.tuples(st.integers(0, 5), st.integers(0, 5)),
    dtype=st.sampled_from(["bool", "uint8", "float32", "int64", "complex64", "U1"]),
)
def test_npy_of_any_dtype_and_shape(tmp_path, shape, dtype):
    path = tmp_path / "a.npy"
    np.save(path, np.zeros(shape, dtype=dtype))
    load_or_reject(path, resolution_m=1.0, threshold=0.5)
