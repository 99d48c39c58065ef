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
# Buildings are hundreds of cells across; RRT*, PRM and the two RRT* of the body's pose use the
# whole limit on every run: 70 queries x 3 runs x 4 planners x 2 s = 1,680 s, about 14 minutes
# on 2 cores before the rest.
time_limit_s: 2.0
memory_limit_mb: 4096
simplify: false
# A 10 cm grid: fine enough for doorways, coarse enough to keep a query in milliseconds.
resolution_m: 0.1
# The robot: a hotel delivery robot, the Pudu BellaBot, 565 x 537 x 1290 mm ("Robot
# dimensions", BellaBot support manual, HUTECH Robotics,
# https://chat.hutechrobotics.com/bellabot.html), so an inscribed radius of 537 / 2 = 0.27 m
# (the same page's minimum travel width of 70 cm leaves it room). The Nav2 planners inflate
# obstacles around it with Nav2's defaults (0.55 m, cost_scaling_factor 10); every row records
# the robot, and the report compares each path's clearance with its radius.
robot:
  name: Pudu BellaBot
  radius_m: 0.27
  inflation_radius_m: 0.55
  cost_scaling_factor: 10
  # Its body: the 565 x 537 mm rectangle of the same page's robot dimensions, long along its
  # direction of travel, centred on the point it turns about (the page gives no axle position:
  # centred is an assumption).
  footprint_m: [[0.2825, 0.2685], [-0.2825, 0.2685], [-0.2825, -0.2685], [0.2825, -0.2685]]
  # The page names no drive; a differential drive (it turns on the spot) is an assumption,
  # that of the delivery robots Nav2 is set up for.
  drive: differential
  limits:
    # Published: "Cruise speed 0.2-1.2 m/s (adjustable)", the same page's specifications.
    max_speed_mps: 1.2
    # Not published; assumptions for a robot carrying open drinks on trays. 0.5 m/s^2 is a
    # fifth of the Nav2 velocity smoother's default (2.5 m/s^2, for small research bases),
    # reaching the top speed in 2.4 s; the tray does not care which way it is pushed, so the
    # sideways (lateral) limit is the same 0.5 m/s^2.
    max_acceleration_mps2: 0.5
    max_lateral_acceleration_mps2: 0.5
    # Not published; assumptions: 1 rad/s moves the body's corners (0.39 m out) at 0.39 m/s,
    # a third of its top speed, and 1 rad/s^2 reaches it in 1 s; the Nav2 velocity smoother's
    # defaults (2.5 rad/s, 3.2 rad/s^2) are for small research bases.
    max_angular_speed_radps: 1.0
    max_angular_acceleration_radps2: 1.0
# The paper's security matrix: the robot's radius plus a 3 cm margin, 3 cells on the 0.1 m grid.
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
  # Across a room or along a corridor, not to the next cell; start and goal where the robot
  # can stand (at least its radius from every obstacle), so that a path's clearance measures
  # the planner, not a start against a wall.
  random: {count: 10, seed: 1, min_distance_m: 5.0, clearance_m: 0.27}
planners:
  astar: {planner: astar}
  jps: {planner: jps}
  bidirectional-astar: {planner: bidirectional-astar, stop: optimal}
  safe-astar-cost: {planner: safe-astar, penalty: cost}
  improved-hybrid-astar: {planner: improved-hybrid-astar}
  # Bidirectional search's meeting-bound stop (stop when the open lists' keys reach the best
  # meeting): with the penalty in the keys they are no lower bounds, so no cost is optimal.
  hybrid-meeting-bound-stop: {planner: improved-hybrid-astar, stop: optimal}
  # The baselines a robotics reviewer expects (see paper.yaml); the Nav2 planners plan for the
  # experiment's robot (above).
  theta-star: {planner: theta-star}
  lazy-theta-star: {planner: lazy-theta-star}
  nav2-smac-2d: {planner: nav2-smac-2d}
  nav2-theta-star: {planner: nav2-theta-star}
  astar-ompl-simplified: {planner: astar, ompl_simplifier: simplify-max}
  ompl-rrtconnect: {planner: ompl-rrtconnect}
  ompl-rrtstar: {planner: ompl-rrtstar}
  ompl-prm: {planner: ompl-prm}
  # The body itself planned in SE(2): OMPL's planners on (x, y, heading), the footprint checked
  # along the motion a differential drive makes between two poses (turn, drive, turn). With
  # path length alone the headings between poses are left to chance; the turn weight charges
  # 0.3 m of length per radian turned in place.
  rrtconnect-se2: {planner: ompl-rrtconnect-se2}
  rrtstar-se2: {planner: ompl-rrtstar-se2}
  rrtstar-se2-turn: {planner: ompl-rrtstar-se2, turn_weight_m: 0.3}
