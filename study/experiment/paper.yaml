# The paper's study: its three maps (reconstructed), its method against traditional A*, every
# component of the method switched off in turn, both readings of its ambiguous rules, and OMPL's
# planners beside them.
name: paper
description: >-
  Cao, Xu, Yao and Zhi's improved hybrid A* (a grid planner, not Dolgov's kinematic Hybrid A*)
  on the reconstructed 10x10, 20x20 and 50x50 hotel maps: the paper's query and 20 random ones
  per map; traditional A*, the full method, its ablations and OMPL's sampling planners.
seed: 2024
movement: "8"
# Five runs per query: the grid planners are deterministic (the runs are timing samples); the
# sampling planners get five independent samplings of each query.
runs: 5
# The maps are at most 50 x 50 cells: RRT-Connect and the grid planners answer in milliseconds,
# and RRT*, PRM, PRM*, BIT* and Informed RRT* have converged close to the optimum well within
# this. Those five use their whole limit on every run, so the limit sets the study's cost. In
# the results/paper of `make reproduce` at 8ed34d4 their median ompl_time_s is 0.33 s and a
# unit (29 configurations x 5 runs) takes a median unit_wall_s of 13.0 s: 63 units / 2 cores,
# 9 min 20 s with the report (`time make reproduce`).
time_limit_s: 0.25
memory_limit_mb: 4096
simplify: false
# The robot of the Nav2 planners and of the report's clearance comparison: the indoor
# experiment's hotel robot (Pudu BellaBot, inscribed radius 0.27 m, see indoor.yaml), with
# Nav2's default inflation.
robot: {name: Pudu BellaBot, radius_m: 0.27, inflation_radius_m: 0.55, cost_scaling_factor: 10}
# The paper's security weight square matrix: safety distance 1 cell (a 3 x 3 matrix), d = 5.
safety: {distance_cells: 1, d: 5, penalty: paper}
maps: [paper-10x10, paper-20x20, paper-50x50]
queries:
  map: true
  # A third of the side (3.3, 6.6 and 16.5 cells), so that no random query is a short hop.
  random: {count: 20, seed: 1, min_distance_fraction: 0.33}
planners:
  astar: {planner: astar}
  # The paper's method as it writes it, its cubic spline included (the planner's own default
  # smoother is our shortcut-arcs, which keeps the clearance and never curls).
  improved-hybrid-astar: {planner: improved-hybrid-astar, smoother: paper}
  hybrid-shortcut-arcs: {planner: improved-hybrid-astar, smoother: shortcut-arcs}
  # Ablations: the paper's method with one component switched off.
  hybrid-no-safety: {planner: improved-hybrid-astar, safety: false, smoother: paper}
  hybrid-no-jps: {planner: improved-hybrid-astar, jps: false, smoother: paper}
  hybrid-no-bidirectional: {planner: improved-hybrid-astar, bidirectional: false, smoother: paper}
  hybrid-no-smoothing: {planner: improved-hybrid-astar, smooth: false}
  # The other smoothers on the same cell paths (the report's smoother table groups every
  # configuration of one search): Nav2's simple smoother, and OMPL's shortcutting followed by
  # its B-spline smoothing (og.PathSimplifier partialShortcutPath + smoothBSpline).
  hybrid-nav2-simple: {planner: improved-hybrid-astar, smoother: nav2-simple}
  hybrid-ompl-shortcut-bspline:
    {planner: improved-hybrid-astar, smooth: false, ompl_simplifier: shortcut-bspline}
  # Single components, with the paper's first-meeting stop where there is a meeting.
  bidirectional-jps-first-meeting: {planner: bidirectional-jps, stop: first-meeting}
  bidirectional-astar-first-meeting: {planner: bidirectional-astar, stop: first-meeting}
  jps: {planner: jps}
  # The other readings of the paper's ambiguous rules.
  # Bidirectional search's meeting-bound stop (stop when the open lists' keys reach the best
  # meeting): with the penalty in the keys they are no lower bounds, so no cost is optimal.
  hybrid-meeting-bound-stop: {planner: improved-hybrid-astar, stop: optimal, smoother: paper}
  # The security matrix with cells beyond the map's edge as free space; every other hybrid
  # counts them as obstacles (outside: blocked), which the paper does not say.
  hybrid-edge-free: {planner: improved-hybrid-astar, outside: free, smoother: paper}
  hybrid-safety-reject: {planner: improved-hybrid-astar, safety_rule: reject, smoother: paper}
  safe-astar-paper: {planner: safe-astar, penalty: paper}
  safe-astar-cost: {planner: safe-astar, penalty: cost}
  # The baselines a robotics reviewer expects: any-angle Theta* and Lazy Theta* (Nash et al.
  # 2010), A* over Nav2's inflation cost as Smac Planner 2D charges it, Nav2's cost-aware Theta*,
  # and A* whose run's path is OMPL's own simplification of it (og.PathSimplifier.simplifyMax).
  # The Nav2 planners plan for the experiment's robot (above).
  theta-star: {planner: theta-star}
  lazy-theta-star: {planner: lazy-theta-star}
  nav2-smac-2d: {planner: nav2-smac-2d}
  nav2-theta-star: {planner: nav2-theta-star}
  astar-ompl-simplified: {planner: astar, ompl_simplifier: simplify-max}
  # OMPL's planners, on the same exact grid validity checker and motion validator.
  ompl-rrtconnect: {planner: ompl-rrtconnect}
  ompl-rrtstar: {planner: ompl-rrtstar}
  ompl-prm: {planner: ompl-prm}
  ompl-bitstar: {planner: ompl-bitstar}
  ompl-fmt: {planner: ompl-fmt}
  ompl-informed-rrtstar: {planner: ompl-informed-rrtstar}
  ompl-prmstar: {planner: ompl-prmstar}
  ompl-rrt: {planner: ompl-rrt}
  ompl-kpiece1: {planner: ompl-kpiece1}
