#!/usr/bin/env python3
"""Figure 3: fluid velocity components u and v with streamlines, from one VTK XML
RectilinearGrid file (fluid/fluid_NNNNNN.vtr) with cell arrays "u" and "v". Reads the
"ascii" format and uncompressed base64 "binary" (header UInt32 or UInt64).
Usage: plot_fluid.py FILE.vtr OUT.png"""
import base64
import os
import struct
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from afloc_plotlib import import_pyplot  # noqa: E402

TYPES = {"Float64": "d", "Float32": "f", "Int32": "i", "Int64": "q", "UInt32": "I", "UInt64": "Q"}


def read_array(node, header_type):
    fmt = node.get("format", "ascii")
    code = TYPES[node.get("type", "Float64")]
    text = (node.text or "").strip()
    if fmt == "ascii":
        return [float(v) for v in text.split()]
    if fmt != "binary":
        raise SystemExit(f"plot_fluid: format '{fmt}' not supported (use ascii or binary)")
    raw = base64.b64decode(text)
    hcode = "Q" if header_type == "UInt64" else "I"
    hsize = struct.calcsize(hcode)
    nbytes = struct.unpack("<" + hcode, raw[:hsize])[0]
    count = nbytes // struct.calcsize(code)
    return list(struct.unpack("<" + code * count, raw[hsize:hsize + nbytes]))


def main():
    vtr, png = sys.argv[1], sys.argv[2]
    root = ET.parse(vtr).getroot()
    if root.get("compressor"):
        raise SystemExit("plot_fluid: compressed VTK data is not supported; write uncompressed")
    header_type = root.get("header_type", "UInt32")
    piece = root.find("./RectilinearGrid/Piece")
    coords = [read_array(a, header_type) for a in piece.find("Coordinates").findall("DataArray")]
    cells = {a.get("Name"): read_array(a, header_type) for a in piece.find("CellData").findall("DataArray")}
    import numpy as np
    x, y = np.array(coords[0]), np.array(coords[1])
    nx, ny = len(x) - 1, len(y) - 1
    xc, yc = 0.5 * (x[1:] + x[:-1]), 0.5 * (y[1:] + y[:-1])
    # VTK order: x fastest; with a one-cell thickness nz = 1.
    u = np.array(cells["u"]).reshape(-1, ny, nx)[0]
    v = np.array(cells["v"]).reshape(-1, ny, nx)[0]
    plt = import_pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, field, name in zip(axes, (u, v), ("u (x-direction)", "v (y-direction)")):
        m = ax.pcolormesh(x * 1e6, y * 1e6, field, shading="flat", cmap="viridis")
        fig.colorbar(m, ax=ax, label=f"{name} (m/s)")
        if nx > 1 and ny > 1:
            ax.streamplot(xc * 1e6, yc * 1e6, u, v, color="w", density=0.8, linewidth=0.6)
        ax.set_xlabel("x (um)")
        ax.set_ylabel("y (um)")
        ax.set_title(f"fluid velocity {name}")
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
