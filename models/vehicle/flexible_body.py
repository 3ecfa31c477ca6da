"""The flexible lower arm on the Exudyn side: rebuild the prepared FEMinterface from the flex
artifact's arrays (no recomputation of modes), and place its interface markers correctly.

Flex-artifact keys used here (written by ``durability reduce``, see docs/user-guide.md "Reduce"):
  ``nodes`` (n, 3) m; ``elements`` (ne, 4|10); ``element_type`` "tet4"|"tet10";
  ``surface_triangles`` (nt, 3|6); ``mass_matrix.{data,indices,indptr}``,
  ``stiffness_matrix.{data,indices,indptr}`` CSR 3n x 3n node-interleaved (kg, N/m);
  ``mode_basis`` (3n, m); ``eigenvalues`` (n_modes,) rad^2/s^2 of the fixed-interface modes;
  ``stress_modes`` (n, 6, m) Pa; ``interface_names`` (k,) str, first = floating frame;
  ``interface.<name>`` node indices, ``interface_weight.<name>`` weights (sum 1),
  ``interface_centre.<name>`` (3,) the weighted centre (m) in the body frame.

Trap (docs/meshing-notes.md, "Exudyn flexible-body paths"): a joint on an interface must sit at the
weighted centre of its nodes (``interface_centre``), not at their plain mean; with the plain mean
the joint prestresses the body (displacement 20x too large, stress 2x).
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np
import scipy.sparse as sp

from models.fe.rigid_motion import skew, skew_columns


def csr_from_arrays(arrays: Mapping[str, np.ndarray], name: str, n_dof: int) -> sp.csr_matrix:
    """The CSR matrix stored as ``<name>.data/.indices/.indptr``."""
    return sp.csr_matrix(
        (arrays[f"{name}.data"], arrays[f"{name}.indices"], arrays[f"{name}.indptr"]),
        shape=(n_dof, n_dof),
    )


def csr_to_arrays(matrix: sp.csr_matrix, name: str) -> dict[str, np.ndarray]:
    m = sp.csr_matrix(matrix)
    return {f"{name}.data": m.data, f"{name}.indices": m.indices, f"{name}.indptr": m.indptr}


def interface_names(arrays: Mapping[str, np.ndarray]) -> list[str]:
    """Interface names in artifact order; the first is the floating frame."""
    return [str(s) for s in np.atleast_1d(arrays["interface_names"])]


def interface_centres(arrays: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Weighted centre (3,) of each interface (m, body frame): where its joint belongs."""
    return {n: np.asarray(arrays[f"interface_centre.{n}"], float) for n in interface_names(arrays)}


def postprocessing_matrix(stress_modes: np.ndarray) -> np.ndarray:
    """(n, 6, m) stress modes -> Exudyn's postProcessingModes matrix (n, 6 m), column 6 j + c."""
    n, _, m = stress_modes.shape
    return np.ascontiguousarray(np.transpose(stress_modes, (0, 2, 1)).reshape(n, 6 * m))


def fem_from_arrays(arrays: Mapping[str, np.ndarray], stress_modes: bool = True) -> Any:
    """An ``exudyn.FEM.FEMinterface`` with nodes, elements, M, K, surface, interface node sets
    (with weights), the Craig-Bampton ``modeBasis``, ``eigenValues`` and ``postProcessingModes``
    (StressLocal) set, ready for ``ObjectFFRFreducedOrderInterface(fem)`` and for
    ``SensorSuperElement(outputVariableType=StressLocal)``."""
    import exudyn as exu
    from exudyn.FEM import FEMinterface

    nodes = np.asarray(arrays["nodes"], float)
    n_dof = 3 * len(nodes)
    kind = "Tet10" if str(arrays["element_type"]) == "tet10" else "Tet4"
    tris = np.asarray(arrays["surface_triangles"])
    fem = FEMinterface()
    fem.metaData = {"source": "durability reduce (flex artifact)"}
    fem.nodes = {"Position": nodes}
    fem.elements = [{"Name": "body", kind: np.asarray(arrays["elements"])}]
    fem.massMatrix = csr_from_arrays(arrays, "mass_matrix", n_dof)
    fem.stiffnessMatrix = csr_from_arrays(arrays, "stiffness_matrix", n_dof)
    surface = {"Name": "surface", "Trigs": tris[:, :3]}
    if tris.shape[1] == 6:
        surface["Trigs6"] = tris
    fem.surface = [surface]
    fem.nodeSets = [
        {
            "Name": n,
            "NodeNumbers": np.asarray(arrays[f"interface.{n}"]),
            "NodeWeights": np.asarray(arrays[f"interface_weight.{n}"]),
            "type": "boundary",
        }
        for n in interface_names(arrays)
    ]
    fem.modeBasis = {"matrix": np.asarray(arrays["mode_basis"]), "type": "HCBmodes"}
    fem.eigenValues = np.asarray(arrays["eigenvalues"])
    if stress_modes:  # (n, 6 m): 60 MB on the shipped arm, read only by StressLocal sensors
        fem.postProcessingModes = {
            "matrix": postprocessing_matrix(np.asarray(arrays["stress_modes"])),
            "outputVariableType": exu.OutputVariableType.StressLocal,
        }
    return fem


def add_interface_markers(
    mbs: Any, ffrf_object: int, arrays: Mapping[str, np.ndarray]
) -> dict[str, int]:
    """One ``MarkerSuperElementRigid`` per interface on an ``ObjectFFRFreducedOrder``, with the
    artifact's weights: its reference point is the weighted centre ``interface_centre``.
    Connect joints there (``position=[]`` with ``mbs.Create*Joint``, or the centre in global
    coordinates). Returns {interface name: marker number}."""
    from exudyn.itemInterface import MarkerSuperElementRigid

    markers = {}
    for name in interface_names(arrays):
        markers[name] = mbs.AddMarker(
            MarkerSuperElementRigid(
                bodyNumber=ffrf_object,
                meshNodeNumbers=np.asarray(arrays[f"interface.{name}"]),
                weightingFactors=np.asarray(arrays[f"interface_weight.{name}"]),
                useAlternativeApproach=True,
            )
        )
    return markers


def scalar_mass(M: sp.spmatrix) -> sp.csr_matrix | None:
    """``Ms`` (n x n) when the node-interleaved mass matrix is exactly ``kron(Ms, I3)`` (every
    node pair's 3x3 block m_ab I: the consistent mass matrix of an isotropic density, as the
    reduce stage assembles it), else None. Checked on the sorted CSR arrays: row 3a + i holds
    the columns 3b + i of row a of Ms with the same values, for i = 0, 1, 2."""
    M = sp.csr_matrix(M)
    if not M.has_sorted_indices:
        M = M.sorted_indices()
    if M.shape[0] % 3 or M.shape[0] != M.shape[1]:
        return None
    counts = np.diff(M.indptr).reshape(-1, 3)
    if np.any(counts != counts[:, :1]):
        return None
    component = np.repeat(np.arange(M.shape[0]) % 3, np.diff(M.indptr))
    if np.any(M.indices % 3 != component):
        return None
    parts = [(M.data[component == i], M.indices[component == i] // 3) for i in range(3)]
    (d0, j0), rest = parts[0], parts[1:]
    if not all(np.array_equal(d0, d) and np.array_equal(j0, j) for d, j in rest):
        return None
    indptr = np.concatenate([[0], np.cumsum(counts[:, 0])])
    return sp.csr_matrix((d0, j0, indptr), shape=(M.shape[0] // 3, M.shape[0] // 3))


def _ffrf_invariants_general(M, psi: np.ndarray, x_ref: np.ndarray) -> dict[str, np.ndarray]:
    """The FFRF inertia invariants by their definitions (Zwoelfer and Gerstmayr 2020), for any
    mass matrix: products of M with the skew columns of the modes (3n x 3m)."""
    n = len(x_ref) // 3
    phit = np.tile(np.eye(3), (n, 1))  # (3n, 3) rigid translations
    x_tilde = skew_columns(x_ref)  # (3n, 3)
    psi_tilde = skew_columns(psi)  # (3n, 3m)
    M_psi, M_psi_tilde = M @ psi, M @ psi_tilde
    M_phit, M_x_tilde = M @ phit, M @ x_tilde
    Mtt = phit.T @ M_phit
    return {
        "Mtt": Mtt,
        "chiU": (M_phit.T @ x_ref) / Mtt[0, 0],
        "inertiaLocal": x_tilde.T @ M_x_tilde,
        "massMatrixReduced": psi.T @ M_psi,
        "mPsiTildePsi": psi_tilde.T @ M_psi,
        "mPsiTildePsiTilde": psi_tilde.T @ M_psi_tilde,
        "mPhitTPsi": phit.T @ M_psi,
        "mPhitTPsiTilde": phit.T @ M_psi_tilde,
        "mXRefTildePsi": x_tilde.T @ M_psi,
        "mXRefTildePsiTilde": x_tilde.T @ M_psi_tilde,
    }


def _ffrf_invariants_isotropic(Ms, psi: np.ndarray, x_ref: np.ndarray) -> dict[str, np.ndarray]:
    """The same invariants for M = kron(Ms, I3), without the 3n x 3m skew columns: with
    P = M Psi (one sparse product of Ms with the modes' n x 3m node rows), M applied to the
    skew columns of any vector field is the skew field of M applied to it (each block m_ab I
    commutes with the skew), so every invariant is a sum over nodes of skew(u)^T p = p x u or
    skew(u)^T skew(p) = (u . p) I - p u^T, i.e. the 3 x 3 component products G[c][d] = U_c^T P_d
    (m x m, dense BLAS). Same values as the general path to rounding; about 10x faster on the
    shipped arm (124 479 DOF, 44 modes)."""
    n, m = len(x_ref) // 3, psi.shape[1]
    U = psi.reshape(n, 3, m)
    P = np.asarray(Ms @ psi.reshape(n, 3 * m)).reshape(n, 3, m)  # M Psi, node blocks
    X = x_ref.reshape(n, 3)
    Q = np.asarray(Ms @ X)  # M x_ref, node blocks
    w = np.asarray(Ms.sum(axis=1)).ravel()  # M phit: each node's mass
    total = float(w.sum())
    G = np.einsum("acj,adk->cdjk", U, P, optimize=True)  # G[c, d] = U_c^T P_d
    H = np.einsum("ac,adk->cdk", X, P, optimize=True)  # H[c, d] = X_c^T P_d
    trace_G = G[0, 0] + G[1, 1] + G[2, 2]
    trace_H = H[0, 0] + H[1, 1] + H[2, 2]
    I3 = np.eye(3)

    def cross_rows(A):  # rows x, y, z of sum_a p x u from the component products A[c, d]
        return np.stack([A[2, 1] - A[1, 2], A[0, 2] - A[2, 0], A[1, 0] - A[0, 1]])

    psi_tilde_psi = cross_rows(G).transpose(1, 0, 2).reshape(3 * m, m)  # row 3j + r
    # (u . p) delta_rc - p_r u_c at row 3j + r, column 3k + c
    tt = I3[None, :, None, :] * trace_G[:, None, :, None] - G.transpose(2, 1, 3, 0)
    s = P.sum(axis=0)  # (3, m): sum over nodes of M Psi
    xt = I3[:, None, :] * trace_H[None, :, None] - H.transpose(1, 2, 0)  # [r, k, c]
    return {
        "Mtt": total * I3,
        "chiU": (w @ X) / total,
        "inertiaLocal": np.trace(X.T @ Q) * I3 - Q.T @ X,
        "massMatrixReduced": trace_G,
        "mPsiTildePsi": psi_tilde_psi,
        "mPsiTildePsiTilde": tt.reshape(3 * m, 3 * m),
        "mPhitTPsi": s,
        "mPhitTPsiTilde": skew(s.T).transpose(1, 0, 2).reshape(3, 3 * m),
        "mXRefTildePsi": cross_rows(H),
        "mXRefTildePsiTilde": xt.reshape(3, 3 * m),
    }


def ffrf_interface_from_arrays(
    arrays: Mapping[str, np.ndarray],
    rigid_body_node_type: str = "NodeType.RotationEulerParameters",
    round_threshold: float = 1e-13,
    stress_modes: bool = True,
) -> Any:
    """``exudyn.FEM.ObjectFFRFreducedOrderInterface`` of the flex artifact, built with vectorised
    numpy instead of Exudyn's per-node Python loops (about 30 s on the shipped arm, under 1 s
    here); the same quantities as ``ObjectFFRFreducedOrderInterface(fem_from_arrays(arrays))``
    (Zwoelfer and Gerstmayr, nodal-based FFRF with modal reduction, 2020): use its
    ``AddObjectFFRFreducedOrder(mbs, ...)`` as usual. ``stress_modes=False`` leaves out the
    post-processing (StressLocal) modes, which only a stress sensor reads (the simulation
    records the modal coordinates and the stress stage recovers the stress from them)."""
    from exudyn.FEM import ObjectFFRFreducedOrderInterface

    fem = fem_from_arrays(arrays, stress_modes)
    psi = np.ascontiguousarray(fem.modeBasis["matrix"], dtype=float)
    M, K = fem.massMatrix, fem.stiffnessMatrix
    n_nodes, n_modes = len(arrays["nodes"]), psi.shape[1]
    x_ref = np.asarray(arrays["nodes"], float).ravel()
    Ms = scalar_mass(M)
    if Ms is None:
        inv = _ffrf_invariants_general(M, psi, x_ref)
    else:
        inv = _ffrf_invariants_isotropic(Ms, psi, x_ref)

    def rounded(A: np.ndarray) -> np.ndarray:  # Exudyn's RoundMatrix(A, threshold * max|A|)
        A = np.array(A)
        A[np.abs(A) < round_threshold * np.abs(A).max()] = 0.0
        return A

    node_type = rigid_body_node_type
    n_rot = 4 if node_type == "NodeType.RotationEulerParameters" else 3
    data = {
        "modeBasis": psi,
        "trigList": np.asarray(fem.GetSurfaceTriangles6() or fem.GetSurfaceTriangles()),
        "postProcessingModes": fem.postProcessingModes,
        "massMatrixReduced": rounded(inv["massMatrixReduced"]),
        "stiffnessMatrixReduced": rounded(psi.T @ (K @ psi)),
        "infoList": np.array([n_modes, n_nodes, 3, n_rot, 3 + n_rot, 3 + n_rot + n_modes]),
        "rigidBodyNodeType": node_type,
        "xRef": x_ref,
        "inertiaLocal": inv["inertiaLocal"],
        "Mtt": inv["Mtt"],
        "totalMass": inv["Mtt"][0, 0],
        "chiU": inv["chiU"],
        "chiUtilde": skew_columns(inv["chiU"]),
        **{k: inv[k] for k in ("mPsiTildePsi", "mPsiTildePsiTilde", "mPhitTPsi")},
        **{k: inv[k] for k in ("mPhitTPsiTilde", "mXRefTildePsi", "mXRefTildePsiTilde")},
    }
    cms = ObjectFFRFreducedOrderInterface()
    cms.SetWithDictionary(data)
    # what Exudyn's LoadFromFile completes after SetWithDictionary (used by user functions)
    cms.massMatrixFFRFreduced = np.zeros((cms.nODE2FFRFreduced, cms.nODE2FFRFreduced))
    cms.massMatrixFFRFreduced[0:3, 0:3] = cms.Mtt
    cms.massMatrixFFRFreduced[cms.nODE2rigid :, cms.nODE2rigid :] = cms.massMatrixReduced
    return cms
