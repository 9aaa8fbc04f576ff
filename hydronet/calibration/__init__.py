"""Calibration: measured rig data in (static force-deflection, frequency responses, time
records), a circuit's parameters fitted to them with exact Jacobians, and what the fit
means (standard errors, correlations, identifiability, profile likelihood).

May import hydronet.export, hydronet.design and the stages below.
"""
