"""Jump Point Search: the search (:mod:`~planners.search.jps.search`), its straight and diagonal
scans (:mod:`~planners.search.jps.scans`), JPS+'s precomputed jump distances
(:mod:`~planners.search.jps.plus`) and bidirectional JPS
(:mod:`~planners.search.jps.bidirectional`).
"""
