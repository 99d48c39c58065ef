"""The grid problem: the map as the searches see it (padded occupancy, per-cell costs), the
movement models, and the tables prepared from a map.
"""
