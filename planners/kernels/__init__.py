"""The compiled machinery every search shares: the numba decorator and its cache's safety net,
the open list (heap), the pooled search state, path tracing, the heuristics, and the
:class:`~planners.kernels.engine.Engine` interface a search engine implements.
"""
