"""Bottom floor: the vehicle in Exudyn, its parameter files and their loader.

Also holds the two cross-cutting helpers every floor needs (``errors``, ``progress``), because
imports run one way only (pipeline -> stages -> models) and these must be importable from all.
"""

import models.exudyn_module  # noqa: E402,F401  (Exudyn's fast build, chosen before its import)
import models.numba_cache  # noqa: E402,F401  (numba cache keyed by all compiled sources)
