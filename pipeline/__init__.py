"""Top floor: CLI, artifact I/O with provenance, and the one runner every entry point uses."""

__version__ = "0.1.0"
