"""Ride stage: ISO 8608 roads, ISO 2631 comfort weighting and the spectral ride of the
linear model.

May import: hydronet.linear and the stages below it."""
