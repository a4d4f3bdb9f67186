"""Modal controllers of the Iron Bird rig (LQG, LQGF, mixed-sensitivity H-infinity, ...).

Populated by the controller-design work (issue 5); the rig's DAQ loop will load controllers
saved from here.
"""
