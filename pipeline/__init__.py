"""Top floor: CLI, artifact I/O with provenance, and the one runner every entry point uses.

May import: stages, meshes and models (the floors below); nothing imports pipeline.
"""

__version__ = "0.1.0"
