"""The optimised reconnaissance planner of docs/model.md section 9.

The land graph of a base and the distances between its road cells are the route layer's
(:mod:`dronego.routes.graph`, shared with the reach of every share of reach);
:mod:`dronego.planner.construct` builds the starting routes (road-following loops,
cheapest insertion); :mod:`dronego.planner.plan` solves a base's problems with PyVRP and
flies the solutions on the field; :mod:`dronego.planner.bound` holds the upper bounds of the
coverage; :mod:`dronego.planner.tables` writes the plans in the walk shards' format and
compares them with the walk.
"""
