"""Planted result tables of A* and the paper's method on the paper maps: the claims' and
Table II's tests know exactly what the data say."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from study.paper import IMPROVED, TABLE_II, TRADITIONAL

PAPER_MAPS = [row.map_name for row in TABLE_II]

# The hybrid's value over A*'s, per metric: every claim's direction holds, no size is exact.
FACTORS = {
    "search_time_s": 0.5,
    "smoothing_time_s": 1.0,
    "expanded_nodes": 0.2,
    "min_clearance_cells": 3.0,
    "unsafe_fraction": 0.4,
    "total_turning_rad": 0.6,
    "length_cells": 1.1,
}


def planted(
    n_queries: int = 12,
    factors: Mapping[str, float] | None = None,
    per_map: Mapping[str, Mapping[str, float]] | None = None,
    *,
    clearance_gain: float | None = None,
    seed: int = 3,
) -> pd.DataFrame:
    """One run per query of A* and the hybrid on each paper map (query 0 is the paper's).

    The hybrid's metric is A*'s times its factor: ``FACTORS`` updated by ``factors`` and, on
    one map, by ``per_map[map]``; with ``clearance_gain``, its minimum clearance is A*'s plus
    that many cells instead.
    """
    rng = np.random.default_rng(seed)
    rows = []
    for map_name in PAPER_MAPS:
        factor = {**FACTORS, **(factors or {}), **((per_map or {}).get(map_name, {}))}
        for q in range(n_queries):
            base = {
                "search_time_s": rng.uniform(1e-4, 2e-4),
                "smoothing_time_s": rng.uniform(1e-3, 2e-3),
                "expanded_nodes": rng.uniform(50, 500),
                "min_clearance_cells": rng.uniform(0.5, 1.0),
                "unsafe_fraction": rng.uniform(0.3, 0.6),
                "total_turning_rad": rng.uniform(3, 6),
                "length_cells": rng.uniform(10, 50),
            }
            for config, scale in ((TRADITIONAL, False), (IMPROVED, True)):
                values = {k: v * (factor[k] if scale else 1.0) for k, v in base.items()}
                if scale and clearance_gain is not None:
                    values["min_clearance_cells"] = base["min_clearance_cells"] + clearance_gain
                rows.append(
                    {
                        "map": map_name,
                        "query_id": "paper" if q == 0 else f"q{q}",
                        "planner_config": config,
                        "run": 0,
                        "solved": True,
                        "safety_distance_cells": 1,
                        **values,
                    }
                )
    return pd.DataFrame(rows)
