"""The virtual Iron Bird rig: model, hardware, experiments, analysis and reports."""
