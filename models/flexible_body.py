"""The flexible lower arm on the Exudyn side: rebuild the prepared FEMinterface from the flex
artifact's arrays (no recomputation of modes), and place its interface markers correctly.

Flex-artifact keys used here (written by ``durability reduce``, see README "reduce"):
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

from models.rigid_motion import skew_columns

FLEX_KEYS = (
    "nodes",
    "elements",
    "element_type",
    "surface_triangles",
    "mode_basis",
    "eigenvalues",
    "stress_modes",
    "interface_names",
    "mass_matrix.data",
    "mass_matrix.indices",
    "mass_matrix.indptr",
    "stiffness_matrix.data",
    "stiffness_matrix.indices",
    "stiffness_matrix.indptr",
)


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


def fem_from_arrays(arrays: Mapping[str, np.ndarray]) -> Any:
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


def ffrf_interface_from_arrays(
    arrays: Mapping[str, np.ndarray],
    rigid_body_node_type: str = "NodeType.RotationEulerParameters",
    round_threshold: float = 1e-13,
) -> Any:
    """``exudyn.FEM.ObjectFFRFreducedOrderInterface`` of the flex artifact, built with vectorised
    numpy instead of Exudyn's per-node Python loops (about 30 s on the shipped arm, under 1 s
    here); the same quantities as ``ObjectFFRFreducedOrderInterface(fem_from_arrays(arrays))``
    (Zwoelfer and Gerstmayr, nodal-based FFRF with modal reduction, 2020): use its
    ``AddObjectFFRFreducedOrder(mbs, ...)`` as usual."""
    from exudyn.FEM import ObjectFFRFreducedOrderInterface

    fem = fem_from_arrays(arrays)
    psi = np.asarray(fem.modeBasis["matrix"])
    M, K = fem.massMatrix, fem.stiffnessMatrix
    n_nodes, n_modes = len(arrays["nodes"]), psi.shape[1]
    x_ref = np.asarray(arrays["nodes"], float).ravel()
    phit = np.tile(np.eye(3), (n_nodes, 1))  # (3n, 3) rigid translations
    x_tilde = skew_columns(x_ref)  # (3n, 3)
    psi_tilde = skew_columns(psi)  # (3n, 3m)
    M_psi, M_psi_tilde = M @ psi, M @ psi_tilde
    M_phit, M_x_tilde = M @ phit, M @ x_tilde

    def rounded(A: np.ndarray) -> np.ndarray:  # Exudyn's RoundMatrix(A, threshold * max|A|)
        A = np.array(A)
        A[np.abs(A) < round_threshold * np.abs(A).max()] = 0.0
        return A

    Mtt = phit.T @ M_phit
    total_mass = Mtt[0, 0]
    chi_u = (M_phit.T @ x_ref) / total_mass
    node_type = rigid_body_node_type
    n_rot = 4 if node_type == "NodeType.RotationEulerParameters" else 3
    data = {
        "modeBasis": psi,
        "trigList": np.asarray(fem.GetSurfaceTriangles6() or fem.GetSurfaceTriangles()),
        "postProcessingModes": fem.postProcessingModes,
        "massMatrixReduced": rounded(psi.T @ M_psi),
        "stiffnessMatrixReduced": rounded(psi.T @ (K @ psi)),
        "infoList": np.array([n_modes, n_nodes, 3, n_rot, 3 + n_rot, 3 + n_rot + n_modes]),
        "rigidBodyNodeType": node_type,
        "xRef": x_ref,
        "inertiaLocal": x_tilde.T @ M_x_tilde,
        "Mtt": Mtt,
        "totalMass": total_mass,
        "chiU": chi_u,
        "chiUtilde": skew_columns(chi_u),
        "mPsiTildePsi": psi_tilde.T @ M_psi,
        "mPsiTildePsiTilde": psi_tilde.T @ M_psi_tilde,
        "mPhitTPsi": phit.T @ M_psi,
        "mPhitTPsiTilde": phit.T @ M_psi_tilde,
        "mXRefTildePsi": x_tilde.T @ M_psi,
        "mXRefTildePsiTilde": x_tilde.T @ M_psi_tilde,
    }
    cms = ObjectFFRFreducedOrderInterface()
    cms.SetWithDictionary(data)
    # what Exudyn's LoadFromFile completes after SetWithDictionary (used by user functions)
    cms.massMatrixFFRFreduced = np.zeros((cms.nODE2FFRFreduced, cms.nODE2FFRFreduced))
    cms.massMatrixFFRFreduced[0:3, 0:3] = cms.Mtt
    cms.massMatrixFFRFreduced[cms.nODE2rigid :, cms.nODE2rigid :] = cms.massMatrixReduced
    return cms
