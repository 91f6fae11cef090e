"""wbc.sim package."""
