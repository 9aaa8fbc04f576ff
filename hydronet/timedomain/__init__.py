"""Time-domain stage: tyres, the nonlinear network, the 14-DOF vehicle, its generated
kernel, simulation and quasi-static damping curves.

May import: hydronet.ride, hydronet.linear and the stages below them."""
