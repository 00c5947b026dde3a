"""Experiments layer: scenarios end to end, calibration, reproduce, results on disk."""
