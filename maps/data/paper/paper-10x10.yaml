# RECONSTRUCTION — not the paper's data.
# Cao, Xu, Yao and Zhi, "An Improved Hybrid A* Algorithm of Path Planning for Hotel Service
# Robot", section III, simulate a 10×10 grid map. The paper publishes only pictures of its maps
# (Fig. 7–9), not the grids, so this map is a faithful reconstruction of what the text describes:
# a 10*10 grid "associated with a real hotel scene" with "several sparse obstacles", here a guest
# room: a wardrobe block, a partition wall, a wall stub, a table, a chair column and a pillar.
# Cell counts, obstacle positions, the query and the 0.5 m cell size are this project's choices;
# results on it are comparable with the paper's Table II in kind, not cell for cell.
name: paper-10x10
description: "reconstruction of the paper's 10*10 hotel grid map — a guest room: a wardrobe block, a partition wall, a wall stub, a table, a chair column and a pillar"
resolution_m: 0.5
licence: BSD-3-Clause (this project)
note: "reconstruction of the paper's 10*10 map from its section III description; not the paper's data"
grid: |
  ..........
  .##...#...
  .##...#...
  ......#...
  ........#.
  ####......
  ......##..
  ..#...##..
  ..#.......
  ..........
queries:
  - {name: paper, start: [0, 9], goal: [9, 0]}
