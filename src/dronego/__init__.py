"""DroneGo: a reproducible drone disaster-response design workflow.

The package is the library behind the Snakemake workflow: pure, typed functions that take
arrays and tables and return them. Workflow scripts are thin adapters around it; nothing here
imports Snakemake. One sub-package per stage of the pipeline (docs/model.md):

- :mod:`dronego.data`: raw inputs, the grid, the field raster and the destinations;
- :mod:`dronego.fleet`: fleet tables, flight ranges, cargo-bay packing, bases, the fleet of
  each base and the containers;
- :mod:`dronego.walk`: the biased random walk (kernel, engine, batches);
- :mod:`dronego.analysis`: route combination, sensitivity and experience learning;
- :mod:`dronego.export`: flight plans for QGroundControl, KML and GeoJSON;
- :mod:`dronego.plots`: the figures, one module per stage;
- :mod:`dronego.report`: the rendered report.

Shared: :mod:`dronego.config`, :mod:`dronego.errors`, :mod:`dronego.files`,
:mod:`dronego.logs`; :mod:`dronego.bench` holds the benchmarks (one module per stage).
"""

__version__ = "0.1.0"
