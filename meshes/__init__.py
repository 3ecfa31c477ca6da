"""The shipped geometry: the lower arm generator (``python -m meshes.generate``) and its outputs.

May import: models; not pipeline or stages.
"""
