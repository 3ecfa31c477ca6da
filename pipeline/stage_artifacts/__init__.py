"""Each stage's artifacts as its command and the campaign read and write them, where that takes
more than :mod:`pipeline.artifacts`' generic I/O: the detailed corner's input artifacts
(:mod:`corner`), the fatigue step's inputs checked against each other (:mod:`fatigue_inputs`)
and its outputs written and read back (:mod:`fatigue`), the report's inputs
(:mod:`report_inputs`, :mod:`report_data`) and the paper studies' figures and tables
(:mod:`paper_study`).

May import: :mod:`pipeline.artifacts`, :mod:`pipeline.checks`, :mod:`pipeline.plan`, stages,
models; not :mod:`pipeline.commands` (commands call in here, never the reverse).
"""
