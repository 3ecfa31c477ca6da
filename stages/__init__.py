"""Middle floor: the stages, each a room of computation over arrays and parameters.

May import: models (any package). A stage never imports pipeline, meshes or another stage:
stages meet only at artifacts (import-linter's independence contract).
"""

import models.runtime.numba_cache  # noqa: F401  (numba cache keyed by all compiled sources)
