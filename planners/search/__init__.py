"""The searches: A* (and Dijkstra), bidirectional A*, Theta* and its lazy and Nav2 variants, and
Jump Point Search with its scans, JPS+ and bidirectional JPS (:mod:`planners.search.jps`),
and the incremental LPA* and D* Lite (:mod:`planners.search.incremental`).
Each is a compiled kernel and an engine class that implements
:class:`planners.kernels.engine.Engine`.
"""
