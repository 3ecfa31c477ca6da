"""Stress recovery at the surface nodes from the stress modes and the modal coordinates.

sigma(node, t) = sum_j X[node, :, j] q_j(t) (Pa): the stress modes X (n_nodes, 6, n_modes; Pa per
unit modal coordinate, body frame) times the modal coordinates q (n_t, n_modes) of the
simulation (docs/exudyn-notes.md, "Stress from modes": only the modal coordinates enter). The product is
done block by block, a block of nodes times a block of time, so the memory is bounded by the
block size whatever the mesh and the length of the run (never n_nodes x n_t x 6 at once); each
block is reduced at once to the equivalent stress and its turning points (compiled); blocks of
nodes run in parallel on one thread per core.

For the critical-plane option the plane's normal-stress weights are folded into the modes first
(n.sigma.n is linear in sigma), so the product gives the planes' normal stresses directly.
"""

from __future__ import annotations

import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numba
import numpy as np
from threadpoolctl import threadpool_limits

from models.runtime.progress import bar
from stages.stress.equivalent import method_code, normal_stress_coefficients
from stages.stress.planes import plane_normals, vertex_normals
from stages.stress.turning_points import TurningPointStream

# Rows x time samples of one product block: 512 x 1024 doubles = 4 MiB, cache-sized.
BLOCK_ROWS = 512
BLOCK_TIME = 1024


@dataclass(frozen=True)
class StressTurningPoints:
    """Equivalent-stress turning points of every channel (CSR), channels node-major."""

    turning_points: np.ndarray  # (n_points,) Pa
    offsets: np.ndarray  # (n_channels + 1,) int64
    channel_node: np.ndarray  # (n_channels,) mesh node index
    channel_plane: np.ndarray  # (n_channels,) plane index (0 unless critical-plane)
    plane_angles: np.ndarray  # (n_planes,) rad from the node's first tangent
    max_abs_equivalent: np.ndarray  # (n_channels,) Pa, largest |equivalent| of the history

    def artifact_arrays(
        self, time: np.ndarray, *, equivalent: str, sign: str, gate: float, event: str
    ) -> dict[str, np.ndarray]:
        """The stress artifact's arrays: these turning points with how they were recovered
        (``equivalent``, ``sign``, ``gate`` Pa), the ``event`` and its history's duration,
        time step (s) and samples (``time`` (n_t,) s of the simulation)."""
        return {
            "turning_points": self.turning_points,
            "offsets": self.offsets,
            "channel_node": self.channel_node,
            "channel_plane": self.channel_plane,
            "plane_angles": self.plane_angles,
            "max_abs_equivalent": self.max_abs_equivalent,
            "equivalent": np.array(equivalent),
            "sign": np.array(sign),
            "gate": np.array(gate),
            "event": np.array(event),
            "duration": np.array(float(time[-1] - time[0])),
            "time_step": np.array(float(time[1] - time[0])),
            "n_samples": np.array(time.size),
        }


def channel_modes(
    stress_modes: np.ndarray,
    nodes_idx: np.ndarray,
    equivalent: str,
    normals: np.ndarray | None,
    n_planes: int,
) -> tuple[np.ndarray, int, np.ndarray]:
    """Modal rows of the channels of ``nodes_idx``: (rows, n_modes), rows per node, angles."""
    x = stress_modes[nodes_idx]  # (nb, 6, m)
    if equivalent != "critical-plane":
        return x.reshape(-1, x.shape[2]), 6, np.zeros(1)
    dirs, theta = plane_normals(normals[nodes_idx], n_planes)  # (nb, P, 3)
    w = normal_stress_coefficients(dirs)  # (nb, P, 6)
    return np.einsum("npc,ncm->npm", w, x).reshape(-1, x.shape[2]), 1, theta


def recover_turning_points(
    stress_modes: np.ndarray,
    modal_q: np.ndarray,
    surface_nodes: np.ndarray,
    *,
    equivalent: str,
    sign: str = "hydrostatic",
    gate: float = 0.0,
    nodes: np.ndarray | None = None,
    surface_triangles: np.ndarray | None = None,
    n_planes: int = 18,
    block_rows: int = BLOCK_ROWS,
    block_time: int = BLOCK_TIME,
    timings: dict[str, float] | None = None,
) -> StressTurningPoints:
    """Turning points of the equivalent stress at ``surface_nodes`` over the whole history.

    ``stress_modes`` (n_nodes, 6, n_modes) Pa per unit modal coordinate; ``modal_q``
    (n_t, n_modes); ``gate`` Pa (hysteresis of the peak-valley filter). The critical-plane
    option needs ``nodes`` and ``surface_triangles`` for the surface normals. ``timings``, if
    given, receives the thread-seconds spent in the products and in the reduction.
    """
    code = method_code(equivalent, sign)
    q = np.asarray(modal_q, dtype=float)
    if q.ndim != 2 or q.shape[1] != stress_modes.shape[2]:
        raise ValueError(f"modal_q must be (n_t, {stress_modes.shape[2]}), got {q.shape}")
    normals = None
    if equivalent == "critical-plane":
        normals = vertex_normals(nodes, surface_triangles)
    per_node_rows = 6 if equivalent != "critical-plane" else n_planes
    per_node_ch = 1 if equivalent != "critical-plane" else n_planes
    nb = max(1, block_rows // per_node_rows)
    qt = np.ascontiguousarray(q.T)  # (m, n_t)
    n_t = q.shape[0]
    theta = channel_modes(stress_modes, surface_nodes[:1], equivalent, normals, n_planes)[2]

    def node_block(b0: int) -> tuple[np.ndarray, np.ndarray, float, float]:
        idx = surface_nodes[b0 : b0 + nb]
        rows_modes, ncomp, _ = channel_modes(stress_modes, idx, equivalent, normals, n_planes)
        stream = TurningPointStream(idx.size * per_node_ch, gate)
        out = np.empty(rows_modes.shape[0] * min(block_time, n_t))
        t_product = t_reduce = 0.0
        for t0 in range(0, n_t, block_time):
            t1 = min(n_t, t0 + block_time)
            # contiguous also for the last, shorter block (the compiled loops run on unit stride)
            rows = out[: rows_modes.shape[0] * (t1 - t0)].reshape(rows_modes.shape[0], t1 - t0)
            c0 = time.perf_counter()
            np.matmul(rows_modes, qt[:, t0:t1], out=rows)
            c1 = time.perf_counter()
            stream.feed(rows, max(code, 0), ncomp)
            t_product += c1 - c0
            t_reduce += time.perf_counter() - c1
        tp, off = stream.result()
        # every channel has at least its first sample, so the segments are never empty; the
        # largest |equivalent| per channel here, on the worker threads, not over all at the end
        max_abs = np.maximum.reduceat(np.abs(tp), off[:-1]) if tp.size else np.zeros(off.size - 1)
        return tp, np.diff(off), t_product, t_reduce, max_abs

    # Blocks of nodes on one thread per core, each doing its own single-threaded products (BLAS
    # limited to one thread: a threaded BLAS spinning beside the compiled loop slows both) and
    # its compiled reduction (which releases the GIL).
    starts = range(0, surface_nodes.size, nb)
    n_workers = max(1, numba.get_num_threads())
    with (
        threadpool_limits(limits=1, user_api="blas"),
        ThreadPoolExecutor(max_workers=n_workers) as pool,
    ):
        results = list(
            bar(pool.map(node_block, starts), total=len(starts), desc="stress", unit="block")
        )
    pieces = [r[0] for r in results]
    counts = [r[1] for r in results]
    if timings is not None:
        # thread-seconds: the wall time of each part is about these over the number of threads
        timings["product_thread_s"] = timings.get("product_thread_s", 0.0) + sum(
            r[2] for r in results
        )
        timings["reduce_thread_s"] = timings.get("reduce_thread_s", 0.0) + sum(
            r[3] for r in results
        )
        timings["threads"] = n_workers
    counts_all = np.concatenate(counts) if counts else np.zeros(0, dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum(counts_all)]).astype(np.int64)
    tp_all = np.concatenate(pieces) if pieces else np.zeros(0)
    max_abs = np.concatenate([r[4] for r in results]) if results else np.zeros(0)
    return StressTurningPoints(
        turning_points=tp_all,
        offsets=offsets,
        channel_node=np.repeat(surface_nodes, per_node_ch).astype(np.int64),
        channel_plane=np.tile(np.arange(per_node_ch), surface_nodes.size).astype(np.int64),
        plane_angles=theta,
        max_abs_equivalent=max_abs,
    )


def stress_history(stress_modes: np.ndarray, modal_q: np.ndarray, node: int) -> np.ndarray:
    """The full stress tensor history (n_t, 6) of one node, Pa (for plots and checks)."""
    return np.asarray(modal_q, dtype=float) @ stress_modes[node].T
