"""Export: a circuit's network as an FMU (FMI 2.0 / 3.0, co-simulation and model exchange)
with C source written from hydronet's derivation, and the linearised network as state-space
matrices.

May import hydronet.design, hydronet.timedomain and the stages below.
"""
