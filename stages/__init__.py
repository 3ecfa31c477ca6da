"""Middle floor: the stages, each a room of computation over arrays and parameters."""

import models.runtime.numba_cache  # noqa: F401  (numba cache keyed by all compiled sources)
