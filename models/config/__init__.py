"""Parameter files: units (:mod:`units`), the schema of each kind of file (:mod:`schemas`),
the loader of TOML tables whose every quantity carries its unit and source (:mod:`params`),
and the materials file (:mod:`materials`).

May import: :mod:`models.runtime`.
"""
