"""A planner query by name: :func:`~planners.query.search.solve` and the resumable
:class:`~planners.query.search.Search`, many queries at once
(:func:`~planners.query.batch.solve_many`), what a query reuses from the ones before it, the
result record, and compiling ahead of any clock (:func:`~planners.query.warm.warm_up`).
"""
