"""The shared route layer: what every stage that makes or reads routes agrees on.

A route is a sequence of flat cell indices (row * width + col) of the field grid, the base
first and last. :mod:`~dronego.routes.columns` names the columns of a route table (walk
shards, plans, pools); :mod:`~dronego.routes.tables` reads them and exports the best routes;
:mod:`~dronego.routes.geometry` gives a route's cells and its line; :mod:`~dronego.routes.graph` is
the land graph of a base (the 3-D moves between its land cells, the shortest paths and
distances the planner flies), :mod:`~dronego.routes.reach` the road cells within reach of a
base over land. The walk, the planner, the analysis and the campaign import this layer; it
imports none of them.
"""
