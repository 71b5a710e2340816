"""Geometric models: transformation matrices, direct and inverse geometric models, loops."""
