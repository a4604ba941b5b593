"""Helpers of benches/peers.py (the numpy/math model of the equations)."""
