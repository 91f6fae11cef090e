"""wbc.plant package."""
