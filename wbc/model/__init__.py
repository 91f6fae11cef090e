"""wbc.model package."""
