"""Geometry of paths on a grid: exact traversal and clearance of segments, polylines, and the
validation of any planner's path.
"""
