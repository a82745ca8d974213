"""Data stage: retrieval of the raw inputs, the grid, the field raster and the destinations
(docs/model.md sections 1 and 2)."""
