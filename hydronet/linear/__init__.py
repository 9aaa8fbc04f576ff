"""Linear dynamics stage: body models, linearised hydraulics, the coupler, modes and
frequency and step responses.

May import: hydronet.statics, hydronet.circuit and the foundation modules."""
