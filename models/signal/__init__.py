"""Kernels on time histories that more than one stage uses: the turning points (peaks and
valleys) of a history, shared by the stress and rainflow stages (:mod:`turning_points`), and
the rainflow matrix, shared by the rainflow and fatigue stages (:mod:`rainflow_matrix`).

May import: :mod:`models.config`, :mod:`models.runtime`; not :mod:`models.fe` or
:mod:`models.formats` (independent siblings).
"""
