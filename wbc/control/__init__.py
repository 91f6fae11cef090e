"""wbc.control package."""
