"""Exports for flight tools: QGroundControl plans, KML and GeoJSON of the chosen routes."""
