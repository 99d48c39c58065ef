# The planners on real building maps: ROS maps of a hospital, a house, a bookstore and an office,
# and the three levels of the Open-RMF demo hotel, all on 10 cm cells.
name: indoor
description: >-
  Real indoor maps (AWS RoboMaker hospital, small house and bookstore, Willow Garage, Open-RMF
  hotel levels L1-L3) at 0.1 m cells with a robot-sized safety distance of 0.3 m: 10 random
  queries of at least 5 m per map; A*, JPS, the safety-aware planners, the paper's improved
  hybrid A* (a grid planner, not Dolgov's kinematic Hybrid A*) and three OMPL planners.
seed: 2024
movement: "8"
runs: 3
# Buildings are hundreds of cells across; RRT* and PRM use the whole limit on every run:
# 70 queries x 3 runs x 2 planners x 2 s = 840 s, about 7 minutes on 2 cores before the rest.
time_limit_s: 2.0
memory_limit_mb: 4096
simplify: false
# A 10 cm grid: fine enough for doorways, coarse enough to keep a query in milliseconds.
resolution_m: 0.1
# A service robot of 0.25 m radius plus a 5 cm margin: 3 cells on the 0.1 m grid.
safety: {distance_m: 0.3, d: 5, penalty: paper}
maps:
  - aws-hospital
  - aws-small-house
  - aws-bookstore
  - willow-garage
  - rmf-hotel-L1
  - rmf-hotel-L2
  - rmf-hotel-L3
queries:
  # Across a room or along a corridor, not to the next cell.
  random: {count: 10, seed: 1, min_distance_m: 5.0}
planners:
  astar: {planner: astar}
  jps: {planner: jps}
  bidirectional-astar: {planner: bidirectional-astar, stop: optimal}
  safe-astar-cost: {planner: safe-astar, penalty: cost}
  improved-hybrid-astar: {planner: improved-hybrid-astar}
  # Bidirectional search's meeting-bound stop (stop when the open lists' keys reach the best
  # meeting): with the penalty in the keys they are no lower bounds, so no cost is optimal.
  hybrid-meeting-bound-stop: {planner: improved-hybrid-astar, stop: optimal}
  ompl-rrtconnect: {planner: ompl-rrtconnect}
  ompl-rrtstar: {planner: ompl-rrtstar}
  ompl-prm: {planner: ompl-prm}
