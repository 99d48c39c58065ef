"""The per-cell arrays a cost-aware search runs with, whichever cost field made them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SafetyCosts:
    """The per-cell arrays a safety-aware search runs with (map-shaped, or ``None``).

    Attributes
    ----------
    enter_cost : ndarray or None
        ``m · d`` charged in ``g`` on entering a cell (``penalty="cost"``).
    priority_bias : ndarray or None
        ``m · d`` added to a node's key only (``penalty="paper"``, formula (6)).
    rejected : ndarray of bool or None
        Cells inside the safety distance, not to be entered first (``safety_rule="reject"``).
    step_scale : ndarray or None
        The factor a move's length is multiplied by in each cell (Nav2's inflation cost,
        :mod:`planners.costs.inflation`).
    blocked : ndarray of bool or None
        Cells never entered, other than the start and the goal (Nav2's lethal and inscribed
        cells); there is no fall-back.
    """

    enter_cost: np.ndarray | None = None
    priority_bias: np.ndarray | None = None
    rejected: np.ndarray | None = None
    step_scale: np.ndarray | None = None
    blocked: np.ndarray | None = None
