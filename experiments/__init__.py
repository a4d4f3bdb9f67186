"""Runnable experiments of the virtual Iron Bird rig (each also runs as a script)."""
