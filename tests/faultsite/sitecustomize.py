"""Imported by Python at start-up when this folder is on PYTHONPATH (tests/fault_planners.py).

It registers the tests' misbehaving planners in every process of a fault test.
"""

from tests.fault_planners import register

register()
