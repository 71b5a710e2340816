"""Reading and writing robot descriptions and expressions as text."""
