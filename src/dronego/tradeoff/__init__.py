"""The trade-offs HELP, Inc. asks to understand (docs/model.md section 14)."""
