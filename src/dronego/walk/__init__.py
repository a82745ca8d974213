"""The biased random walk ("drunk man") route planner of MODEL.md section 6.

:mod:`dronego.walk.kernel` is the numba-compiled engine; :mod:`dronego.walk.engine` is its
typed Python interface (settings, validation, tables of results).
"""
