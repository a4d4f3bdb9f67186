"""FRF export: universal file format dataset 58 (pyuff) and MATLAB .mat (scipy.io.savemat).

UFF: one dataset 58 record per output-input pair (function type 4, FRF), complex double
values on an even frequency axis in Hz (start and step are printed with 6 significant
digits by the format, so the axis reads back to about 1e-5 relative; pyuff's uneven form is
no more precise). Response
nodes are the accelerometers (default 1..4, direction +3: wing-normal, positive up), reference
nodes the inputs (default 101, 102, ..., +3). Units are labels on the record (``output_units``,
``input_units``, e.g. "in/s^2" per "V" or "N"); the specific data types are acceleration (12)
over excitation force (13) when the input unit is N, general (1) otherwise (UFF has no code for
volts). Files are written atomically: a temporary name in the same folder, then os.replace.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import pyuff
import scipy.io

from rig.io import atomic_path

FORCE_UNITS = ("N", "lbf")


def write_uff58(path, f_hz, H, *, output_units: str = "in/s^2", input_units: str = "V",
                output_names: Sequence[str] | None = None, input_names: Sequence[str] | None = None,
                response_nodes: Sequence[int] | None = None, reference_nodes: Sequence[int] | None = None,
                description: str = "", node_coordinates_m: dict[int, Sequence[float]] | None = None) -> int:
    """Write H (nf, no, ni) on f_hz (nf,) Hz as no * ni dataset-58 records; returns the count of 58s.

    Before them: a dataset 164 (the units: inches and pounds-force when the outputs are in in/s^2,
    SI otherwise, with the factors to SI) and, given ``node_coordinates_m`` {node: (x, y, z) m},
    a dataset 15 with the response and reference nodes' positions (written in the 164's length
    unit), so other modal tools show labelled FRFs on a geometry.
    """
    f = np.asarray(f_hz, dtype=float)
    H = np.asarray(H, dtype=complex)
    if H.ndim != 3 or H.shape[0] != f.size:
        raise ValueError(f"FRF must be (nf, no, ni) with nf = {f.size}, got shape {H.shape}")
    if f.size < 2 or np.any(np.diff(f) <= 0):
        raise ValueError("frequency axis must hold at least 2 strictly increasing values (Hz)")
    _, no, ni = H.shape
    rnodes = list(response_nodes or range(1, no + 1))
    qnodes = list(reference_nodes or range(101, 101 + ni))
    onames = list(output_names or [f"out{o + 1}" for o in range(no)])
    inames = list(input_names or [f"in{i + 1}" for i in range(ni)])
    if len(rnodes) != no or len(onames) != no or len(qnodes) != ni or len(inames) != ni:
        raise ValueError(f"need {no} output and {ni} input nodes/names for an FRF of shape {H.shape}")
    force = input_units in FORCE_UNITS
    sets = []
    for o in range(no):
        for i in range(ni):
            sets.append(pyuff.prepare_58(
                binary=0, func_type=4, rsp_node=int(rnodes[o]), rsp_dir=3, ref_node=int(qnodes[i]), ref_dir=3,
                rsp_ent_name=onames[o][:10], ref_ent_name=inames[i][:10],
                id1=f"FRF {onames[o]} / {inames[i]}"[:80], id2=description[:80] or "NONE",
                id4=f"{output_units} per {input_units}"[:80],
                abscissa_spacing=1, abscissa_spec_data_type=18, abscissa_axis_units_lab="Hz",
                ordinate_spec_data_type=12, ordinate_len_unit_exp=1, ordinate_axis_units_lab=output_units[:20],
                orddenom_spec_data_type=13 if force else 1, orddenom_force_unit_exp=1 if force else 0,
                orddenom_axis_units_lab=input_units[:20], data=H[:, o, i].copy(), x=f.copy()))
    inch = output_units.startswith("in")
    length = 0.0254 if inch else 1.0  # 164's factors: file unit -> SI
    head = [pyuff.prepare_164(units_code=7 if inch else 1, units_description="IN: inch, lbf, s" if inch else "SI: m, N, s",
                              temp_mode=2, length=length, force=4.4482216 if inch else 1.0, temp=1.0, temp_offset=273.15)]
    if node_coordinates_m:
        nodes = sorted(int(n) for n in node_coordinates_m)
        missing = sorted((set(rnodes) | set(qnodes)) - set(nodes))
        if missing:
            raise ValueError(f"node_coordinates_m lacks nodes {missing} of the FRF")
        xyz = np.array([node_coordinates_m[n] for n in nodes], dtype=float) / length
        head.append(pyuff.prepare_15(node_nums=nodes, def_cs=[0] * len(nodes), disp_cs=[0] * len(nodes),
                                     color=[1] * len(nodes), x=xyz[:, 0], y=xyz[:, 1], z=xyz[:, 2]))
    with atomic_path(path, create=False) as tmp:  # pyuff must create the file itself
        pyuff.UFF(str(tmp)).write_sets(head + sets, mode="overwrite")
    return len(sets)


def read_uff58(path) -> dict:
    """Read the dataset-58 records back: {"f_hz" (nf,), "H" (nf, no, ni), "response_nodes",
    "reference_nodes", "output_units", "input_units", "n_records", "units_code" (dataset 164's,
    None without one), "nodes_m" ({node: (x, y, z) m} from a dataset 15, empty without one)};
    outputs and inputs are ordered by node number."""
    u = pyuff.UFF(str(path))
    sets = u.read_sets() if u.get_n_sets() else []
    if isinstance(sets, dict):  # pyuff returns a file of one set as the set itself
        sets = [sets]
    recs = [d for d in sets if d.get("type") == 58]
    if not recs:
        raise ValueError(f"{path}: no dataset 58 records")
    rn = sorted({int(d["rsp_node"]) for d in recs})
    qn = sorted({int(d["ref_node"]) for d in recs})
    f = np.asarray(recs[0]["x"], dtype=float)
    H = np.full((f.size, len(rn), len(qn)), np.nan, dtype=complex)
    for d in recs:
        H[:, rn.index(int(d["rsp_node"])), qn.index(int(d["ref_node"]))] = d["data"]
    units = next((d for d in sets if d.get("type") == 164), None)
    length = float(units["length"]) if units is not None else 1.0
    nodes = {}
    for d in (d for d in sets if d.get("type") in (15, 2411)):
        for n, x, y, z in zip(np.atleast_1d(d["node_nums"]), np.atleast_1d(d["x"]), np.atleast_1d(d["y"]), np.atleast_1d(d["z"])):
            nodes[int(n)] = (float(x) * length, float(y) * length, float(z) * length)
    return {"f_hz": f, "H": H, "response_nodes": rn, "reference_nodes": qn,
            "output_units": recs[0].get("ordinate_axis_units_lab", "").strip(),
            "input_units": recs[0].get("orddenom_axis_units_lab", "").strip(), "n_records": len(recs),
            "units_code": None if units is None else int(units["units_code"]), "nodes_m": nodes}


def save_mat(path, f_hz, H, *, coherence=None, modes=None, output_units: str = "in/s^2",
             input_units: str = "V", extra: dict | None = None) -> None:
    """MATLAB .mat of the FRFs and the identified model, atomically.

    Variables: f_hz (nf, 1) Hz; H (nf, no, ni) complex; coherence (nf, no, ni) if given; units;
    from ``modes`` (an Identification or anything with f_hz, zeta, poles, residues, names):
    frequency_hz, damping_ratio, poles (rad/s), residues (m, no, ni), shapes (m, no), names.
    """
    data = {"f_hz": np.asarray(f_hz, dtype=float)[:, None], "H": np.asarray(H, dtype=complex),
            "output_units": output_units, "input_units": input_units}
    if coherence is not None:
        data["coherence"] = np.asarray(coherence, dtype=float)
    if modes is not None:
        data.update(frequency_hz=np.asarray(modes.f_hz, dtype=float), damping_ratio=np.asarray(modes.zeta, dtype=float),
                    poles_rad_s=np.asarray(modes.poles, dtype=complex), residues=np.asarray(modes.residues, dtype=complex),
                    shapes=np.asarray(modes.shapes, dtype=complex),
                    names=np.array(list(getattr(modes, "names", [])), dtype=object))
    data.update(extra or {})
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            scipy.io.savemat(fh, data, do_compression=True)
