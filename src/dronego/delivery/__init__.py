"""Medical deliveries as an operation (docs/model.md section 13)."""
