# Replanning episodes (`study replan replanning`): the building changes under the robot and
# every configuration replans. On the Open-RMF hotel's first two levels, a door closes in
# front of the robot and opens again, and carts stop on the corridor ahead; on the Moving AI
# arena, seeded random blocks fall on the path ahead. The `queries` give each map's random
# trips (on the hotel levels, carts stop on them too).
name: replanning
description: >-
  Replanning episodes on the Open-RMF hotel levels L1 and L2 (doors closing and opening,
  carts stopping on the path ahead) at 0.1 m cells and on the Moving AI arena (seeded random
  blocks on the path ahead): A*, JPS, bidirectional JPS (first meeting and optimal), the
  paper's improved hybrid A* (a grid planner, not Dolgov's kinematic Hybrid A*), LPA* and
  D* Lite, and A* and first-meeting JPS with hysteresis.
seed: 2029
movement: "8"
# The robot of the indoor experiment (see indoor.yaml for where each number comes from): the
# trip's time under its limits is measured beside the trip's length.
robot:
  name: Pudu BellaBot
  radius_m: 0.27
  footprint_m: [[0.2825, 0.2685], [-0.2825, 0.2685], [-0.2825, -0.2685], [0.2825, -0.2685]]
  drive: differential
  limits: {max_speed_mps: 1.2, max_acceleration_mps2: 0.5, max_lateral_acceleration_mps2: 0.5,
           max_angular_speed_radps: 1.0, max_angular_acceleration_radps2: 1.0}
safety: {distance_m: 0.3, d: 5, penalty: paper}
maps:
  - {map: rmf-hotel-L1, options: {resolution_m: 0.1}}
  - {map: rmf-hotel-L2, options: {resolution_m: 0.1}}
  - arena
queries:
  # Trips of at least 10 m between places where the robot's body fits.
  random: {count: 8, seed: 11, min_distance_m: 10, clearance_m: 0.3}
planners:
  astar: {planner: astar}
  jps: {planner: jps}
  bidirectional-jps: {planner: bidirectional-jps}
  jps-first-meeting: {planner: bidirectional-jps, stop: first-meeting}
  improved-hybrid-astar: {planner: improved-hybrid-astar}
  lpa-star: {planner: lpa-star}
  dstar-lite: {planner: dstar-lite}
episodes:
  step_m: 0.5
  max_ticks: 400
  oscillation_window: 10
  hysteresis:
    - {config: astar, factor: 1.1}
    - {config: jps-first-meeting, factor: 1.1}
  list:
    # Through the lobby's door 2 (L1_door2): it closes when the robot is 2 m from it and opens
    # 10 ticks later; the robot waits (the door is the only way), then goes on.
    - id: door2-closes
      map: rmf-hotel-L1
      start: [94, 86]
      goal: [94, 166]
      events:
        - {id: door2, door: L1_door2, within_m: 2.0, for_ticks: 10}
    # The same trip with a cart stopping 3 m ahead of the robot, moving on 8 ticks later.
    - id: door2-cart
      map: rmf-hotel-L1
      start: [94, 86]
      goal: [94, 166]
      events:
        - {id: cart, cart_m: [1.0, 0.6], ahead_m: 3.0, at_tick: 2, for_ticks: 8}
    # A guest-floor door (L2_door12) closing ahead of the robot for 6 ticks.
    - id: door12-closes
      map: rmf-hotel-L2
      start: [92, 204]
      goal: [172, 204]
      events:
        - {id: door12, door: L2_door12, within_m: 1.5, for_ticks: 6}
  # Every random trip of the maps: three carts or blocks on the path ahead, one every 3
  # ticks, each gone 6 ticks after it came.
  random: {maps: [rmf-hotel-L1, rmf-hotel-L2, arena], seed: 5, blocks: 3, size_m: [0.6, 1.5],
           ahead_m: [1.5, 4.0], every_ticks: 3, for_ticks: 6}
