"""Static stage: working point, the symbolic derivation (the only sympy code), its numeric
evaluation, stiffness, certificate, check and nonlinear static curves.

May import: hydronet.circuit and the foundation modules."""
