"""DroneGo: a reproducible drone disaster-response design workflow.

The package is the library behind the Snakemake workflow: pure, typed functions
that take arrays and tables and return them. Workflow scripts are thin adapters
around it; nothing here imports Snakemake.
"""

__version__ = "0.1.0"
