"""Methods that combine searches, cost fields and smoothing into one planner: the paper's
improved hybrid A* (:mod:`planners.methods.hybrid`). Only the registry imports them.
"""
