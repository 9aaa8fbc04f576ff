"""Circuit stage: components, the netlist, circuit and vehicle files, parameter overrides.

May import: the foundation modules (hydronet.errors, files, textutil, progress) only."""
