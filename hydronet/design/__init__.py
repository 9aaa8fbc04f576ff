"""Design stage: topology enumeration, synthesis, circuit-file writing and sweeps.

May import: hydronet.timedomain and every stage below it."""
