"""The circuit editor in the browser, ``hydronet edit``: a circuit drawn as the graph it is,
edited with the mouse, checked live (mode stiffness, the decoupling certificate, claims,
pressures and modes) and saved in the project's own format, comments kept.

May import hydronet.pictures (the schematic's layout) and the stages below. Only
:mod:`hydronet.editor.app` and :mod:`hydronet.editor.server` import the ``edit`` extra
(Panel, panel-reactflow, Bokeh); the rest is plain Python and runs without it.
"""
