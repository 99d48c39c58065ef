"""The OMPL problem over the robot's pose: its headings, its counted checkers, its planners."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planners.errors import PlannerConfigError
from planners.ompl import checker_counts, make_ompl_planner, make_pose_setup, make_setup


def test_start_and_goal_are_offered_at_the_headings_where_the_body_fits():
    asked = []
    ss = make_pose_setup(
        np.zeros((4, 8), bool),
        (0, 0),
        (7, 3),
        pose_free=lambda x, y, yaw: asked.append(yaw) or yaw < 0.0,  # "up" in the cell frame
        motion_free=lambda *poses: True,
        headings=8,
    )
    # (the binding's getStartState hands out a state it later frees twice: not read here)
    assert ss.getProblemDefinition().getStartStateCount() == 4
    assert ss.getGoal().getStateCount() == 4
    assert asked == pytest.approx([-math.pi + k * math.pi / 4 for k in range(8)] * 2)
    # the distance is the centres' (a turn on the spot travels nothing)
    si = ss.getSpaceInformation()
    a, b = si.allocState(), si.allocState()
    a.setXY(0.5, 0.5), a.setYaw(0.25)
    b.setXY(3.5, 4.5), b.setYaw(-2.0)
    assert si.distance(a, b) == pytest.approx(5.0)


def test_its_checkers_are_counted_as_the_grid_setup_s():
    calls = []
    ss = make_pose_setup(
        np.zeros((4, 8), bool),
        (0, 0),
        (7, 3),
        pose_free=lambda x, y, yaw: True,
        motion_free=lambda *poses: calls.append(poses) or len(calls) % 2 == 1,
        headings=1,
    )
    si = ss.getSpaceInformation()
    a, b = si.allocState(), si.allocState()
    a.setXY(0.5, 0.5), a.setYaw(0.25)
    b.setXY(3.5, 1.5), b.setYaw(-1.0)
    assert [si.checkMotion(a, b), si.checkMotion(b, a), si.isValid(a)] == [True, False, True]
    assert calls[0] == pytest.approx((0.5, 0.5, 0.25, 3.5, 1.5, -1.0))
    counts = checker_counts(ss)
    assert (counts.motion_checks, counts.valid_motions, counts.state_checks) == (2, 1, 1)


def test_a_planner_over_the_pose_refuses_the_grid_problem():
    ss = make_setup(np.zeros((4, 4), bool), (0, 0), (3, 3))
    with pytest.raises(PlannerConfigError, match="plans the robot's pose"):
        make_ompl_planner("ompl-rrtstar-se2", ss.getSpaceInformation(), None)
