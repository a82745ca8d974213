"""Analyses of the walks: route combination, sensitivity and experience learning (docs/model.md
sections 7 and 8)."""
