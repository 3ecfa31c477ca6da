"""Where the project lies: the one ``PROJECT_ROOT`` every floor resolves its shipped files from."""

from __future__ import annotations

from pathlib import Path

# models/runtime/paths.py -> the checkout (or the installed tree) that holds pipeline/, stages/,
# models/ and meshes/.
PROJECT_ROOT = Path(__file__).resolve().parents[2]
