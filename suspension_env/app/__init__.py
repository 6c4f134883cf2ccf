"""The interactive analysis page (``suspension-env app``), on Dash, served by waitress.

:mod:`.inputs` (fields, presets, validation), :mod:`.compute` (the package's analysis, frequency
response and evaluation for one request), :mod:`.results` and :mod:`.figures` (formatting and
drawing), :mod:`.answer` (a tab's callback answer, as the page receives it), :mod:`.cache` and
:mod:`.admission` (results computed once by scenario; a bound on waiting requests), :mod:`.service`
(the analysis workers behind the page), :mod:`.callbacks` (bounds and checks of the callback route),
:mod:`.hosts` (the warning for an address beyond this machine), :mod:`.layout` and :mod:`.server`
(the Dash page, its callbacks and the server), :mod:`.cli`. Dash, Plotly and waitress (the ``app``
extra) are not imported by :mod:`.inputs`, :mod:`.compute`, :mod:`.results`, :mod:`.cache`,
:mod:`.admission`, :mod:`.hosts` and :mod:`.cli` (until it serves).
"""
