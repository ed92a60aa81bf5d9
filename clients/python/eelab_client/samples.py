"""A run's stored time series (GET /api/v1/runs/{id}/samples) as rows.

Columns (units in the names): t_s, x_m, y_m, z_m, roll_deg, pitch_deg, yaw_deg, speed_m_s,
power_w, energy_j, distance_m; one row per output sample at the run's output.rate_hz.
"""
from __future__ import annotations

import csv
import io
from typing import Any, Dict, List, Mapping, Optional

Row = Dict[str, Optional[float]]


def parse_samples_json(doc: Mapping[str, Any]) -> List[Row]:
    """``{"columns": [...], "rows": [[...], ...]}`` to one dict per sample (column -> value)."""
    columns = list(doc["columns"])
    out: List[Row] = []
    for values in doc["rows"]:
        if len(values) != len(columns):
            raise ValueError(f"a samples row has {len(values)} values for {len(columns)} columns")
        out.append({c: (None if v is None else float(v)) for c, v in zip(columns, values)})
    return out


def parse_samples_csv(text: str) -> List[Row]:
    """The CSV form (one header row, then numbers; empty cells are None) to one dict per sample."""
    reader = csv.reader(io.StringIO(text))
    try:
        columns = next(reader)
    except StopIteration:
        return []
    out: List[Row] = []
    for values in reader:
        if not values:
            continue
        if len(values) != len(columns):
            raise ValueError(f"a samples row has {len(values)} cells for {len(columns)} columns")
        out.append({c: (float(v) if v != "" else None) for c, v in zip(columns, values)})
    return out
