"""Point-cloud files: PLY (binary, with colours, through trimesh) and CSV (x, y, z in metres and one value column).

Both take points (N, 3) [m]; the bytes are what the browser downloads and what `pendant workspace --out` writes.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

# Rows formatted per step: one %-format over a block is ~2.5× faster than np.savetxt's per-row loop.
_CSV_BLOCK = 100_000


def ply_bytes(points_m: ArrayLike, colors: ArrayLike | None = None) -> bytes:
    """A binary little-endian PLY of points (N, 3) [m] with optional colours (N, 3) uint8 (stored RGBA, alpha 255)."""
    import trimesh  # imported here: the CLI's other commands do not pay for it

    p = np.asarray(points_m, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"ply_bytes: points must have shape (N, 3), got {p.shape}")
    c = None if colors is None else np.asarray(colors, dtype=np.uint8)
    if c is not None and c.shape != (p.shape[0], 3):
        raise ValueError(f"ply_bytes: colors must have shape ({p.shape[0]}, 3), got {c.shape}")
    data = trimesh.PointCloud(p, colors=c).export(file_type="ply")
    return data if isinstance(data, bytes) else str(data).encode()


def csv_bytes(points_m: ArrayLike, values: ArrayLike | None = None, value_name: str = "value") -> bytes:
    """CSV with a header: x_m,y_m,z_m[,value_name]; positions with 6 decimals (1 µm), values with 6 significant
    digits."""
    p = np.asarray(points_m, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"csv_bytes: points must have shape (N, 3), got {p.shape}")
    cols = [p]
    header = "x_m,y_m,z_m"
    row = "%.6f,%.6f,%.6f"
    if values is not None:
        v = np.asarray(values, dtype=np.float64).reshape(-1)
        if v.shape[0] != p.shape[0]:
            raise ValueError(f"csv_bytes: {v.shape[0]} values for {p.shape[0]} points")
        if "," in value_name or "\n" in value_name:
            raise ValueError(f"csv_bytes: bad column name {value_name!r}")
        cols.append(v[:, None])
        header += f",{value_name}"
        row += ",%.6g"
    a = np.hstack(cols)
    parts = [header + "\n"]
    for s in range(0, a.shape[0], _CSV_BLOCK):
        block = a[s : s + _CSV_BLOCK]
        parts.append(((row + "\n") * block.shape[0]) % tuple(block.ravel().tolist()))
    return "".join(parts).encode("ascii")
