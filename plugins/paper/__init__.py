"""``tampkit-paper``: reproduces the paper's learned-mapping results.

``tampkit-paper report=crossval|table1|heatmap|table2 hydra.run.dir=DIR`` writes
the report's JSON and pictures into ``DIR``.
"""
