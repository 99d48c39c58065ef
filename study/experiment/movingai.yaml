# The planners on the Moving AI benchmark maps, against the .scen files' optimal lengths.
name: movingai
description: >-
  Every shipped Moving AI map (2D benchmark and MAPF sets) with 10 sampled .scen queries each:
  the exact grid planners against the files' optimal lengths, the safety-aware ones and the
  paper's improved hybrid A* (a grid planner, not Dolgov's kinematic Hybrid A*), and three OMPL
  planners.
seed: 2024
# The movement model the .scen optimal lengths are computed for.
movement: "8"
runs: 3
# RRT* and PRM use the whole limit on every run: 160 queries x 3 runs x 2 planners x 1 s
# = 960 s, about 8 minutes on 2 cores before the other planners.
time_limit_s: 1.0
memory_limit_mb: 4096
simplify: false
# Every catalogue map of family "movingai" (tests/study/test_experiment.py checks the list).
maps:
  - 8room_000
  - arena
  - maze512-1-0
  - random512-10-0
  - den312d
  - empty-16-16
  - empty-8-8
  - ht_mansion_n
  - lak303d
  - maze-128-128-10
  - maze-32-32-2
  - random-32-32-10
  - random-64-64-10
  - room-32-32-4
  - room-64-64-8
  - warehouse-10-20-10-2-1
queries:
  scen: {sample: 10, seed: 1}
planners:
  dijkstra: {planner: dijkstra}
  astar: {planner: astar}
  jps: {planner: jps}
  bidirectional-astar: {planner: bidirectional-astar, stop: optimal}
  bidirectional-jps: {planner: bidirectional-jps, stop: optimal}
  safe-astar: {planner: safe-astar}
  improved-hybrid-astar: {planner: improved-hybrid-astar}
  ompl-rrtconnect: {planner: ompl-rrtconnect}
  ompl-rrtstar: {planner: ompl-rrtstar}
  ompl-prm: {planner: ompl-prm}
