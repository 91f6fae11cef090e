"""wbc.report package."""
