"""The interactive analysis page (``suspension-env app``), on Dash.

:mod:`.inputs` (fields, presets, validation), :mod:`.compute` (the package's analysis, frequency
response and evaluation for one request), :mod:`.results` and :mod:`.figures` (formatting and
drawing), :mod:`.layout` and :mod:`.server` (the Dash page and its callbacks), :mod:`.cli`. Dash and
Plotly (the ``app`` extra) are imported only by the last four.
"""
