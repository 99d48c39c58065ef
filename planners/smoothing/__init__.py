"""Path smoothers by name (:data:`~planners.smoothing.smoothers.SMOOTHERS`): shortcut-arcs (the
default), the paper's cubic spline and Nav2's simple smoother.
"""
