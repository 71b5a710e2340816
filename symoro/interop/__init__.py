"""Bridges to other robotics tools (Pinocchio now; URDF later)."""
