"""The biased random walk ("drunk man") route planner of docs/model.md section 6.

:mod:`dronego.walk.kernel` is the numba-compiled engine, on the padded lattice of
:mod:`dronego.walk.lattice`, with the per-state helpers of :mod:`dronego.walk.steps` and one
random stream per walker from :mod:`dronego.walk.rng`; :mod:`dronego.walk.engine` is its
typed Python interface (settings, validation, tables of results); :mod:`dronego.walk.batch`
holds shards, summaries and route exports; :mod:`dronego.walk.reference` is the literal
one-proposal-at-a-time model in plain Python that the tests and the benchmark check the
engine against.
"""
