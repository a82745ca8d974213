"""Fleet stage: problem-data tables, flight ranges, cargo-bay packing, base placement, fleet per
base and container filling (docs/model.md sections 1 and 3 to 5)."""
