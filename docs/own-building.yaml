# A comparison on your own building for your own robot: the shipped `indoor` experiment
# (study/experiment/indoor.yaml) with your maps and your robot's size. Map files are read
# relative to this file's folder. Copy it, change the maps and the robot, and run it:
#   .venv/bin/study run my-building.yaml --dry-run
#   .venv/bin/study run my-building.yaml --out results/my-building
#   .venv/bin/study report results/my-building
name: my-building
description: >-
  The indoor experiment's planners on a ROS map and an Open-RMF level, for a robot of
  0.32 m inscribed radius.
seed: 2024
movement: "8"
runs: 3
time_limit_s: 2.0
memory_limit_mb: 4096
simplify: false
# Every map is resampled to 10 cm cells (a ROS map's own resolution may be finer).
resolution_m: 0.1
# Your robot: its inscribed radius (half its narrowest width, for a robot that is not round)
# and the inflation that Nav2's planners put around it.
robot: {name: my robot, radius_m: 0.32, inflation_radius_m: 0.55, cost_scaling_factor: 10}
# The paper's security matrix: the robot's radius and a margin, in metres.
safety: {distance_m: 0.35, d: 5, penalty: paper}
maps:
  # Two shipped maps by their catalogue names (`study maps list`): a ROS map_server map and a
  # level of an Open-RMF building. Your own files go here the same way, by their paths:
  #   - path/to/map.yaml                                   (ROS: the YAML beside its image)
  #   - {map: path/to/x.building.yaml, options: {level: L1}}   (Open-RMF: one entry per level)
  - aws-small-house
  - rmf-hotel-L1
queries:
  # Start and goal where the robot can stand: at least its radius from every obstacle.
  random: {count: 10, seed: 1, min_distance_m: 5.0, clearance_m: 0.32}
planners:
  astar: {planner: astar}
  jps: {planner: jps}
  safe-astar-cost: {planner: safe-astar, penalty: cost}
  improved-hybrid-astar: {planner: improved-hybrid-astar}
  theta-star: {planner: theta-star}
  nav2-smac-2d: {planner: nav2-smac-2d}
  nav2-theta-star: {planner: nav2-theta-star}
  ompl-rrtconnect: {planner: ompl-rrtconnect}
