"""Per-cell cost fields a safety-aware search runs with: the paper's security weight matrix, Nav2's
inflation, and :class:`~planners.costs.safety.SafetyCosts`, the arrays they become.
"""
