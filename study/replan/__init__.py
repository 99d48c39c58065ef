"""Replanning episodes: the map changes under the robot, every configuration replans.

An episode (:mod:`study.replan.episodes`) is a map, a start, a goal, a step and seeded events
(:mod:`study.replan.events`). Each configuration drives its own robot through it
(:mod:`study.replan.runner`), replanning with its own planner (:mod:`study.replan.planning`),
and every replan is measured: latency, work beside a fresh A*'s, how far the path moved
(:mod:`study.replan.frechet`), on which side of each placed obstacle it passes
(:mod:`study.replan.homotopy`), and the executed trip against the hindsight optimum.
:mod:`study.replan.store` writes the tables of a results folder.
"""
