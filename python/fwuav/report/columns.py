"""The columns the report reads from fwuav's CSV files (the files may hold more; see model.md §10
for the full headers), and the reader that turns them into numpy arrays."""

from collections.abc import Sequence

import numpy as np

from fwuav.csvio import SWEEP_COLUMNS, RowFilter, numeric_column, read_columns

TRAIN_COLS = ["episode", "strategy", "norm_ee"]
EP_COLS = ["strategy", "uavs", "norm_ee", "norm_throughput", "norm_energy"]
TRIAL_COLS = ["episode", "strategy", "uavs", "users"]
STEPS_COLS = ["episode", "strategy", "t", "uav", "x_m", "y_m", "height_m"]
TRANSIT_COLS = ["episode", "strategy", "t", "uav", "radius_m", "height_m"]
SWEEP_COLS = list(SWEEP_COLUMNS)
METRICS = ["norm_ee", "norm_throughput", "norm_energy"]
METRIC_LABEL = {
    "norm_ee": "Normalised EE",
    "norm_throughput": "Normalised throughput",
    "norm_energy": "Normalised energy",
}

Columns = dict[str, np.ndarray]


def read_csv(
    path: str,
    required: Sequence[str],
    text_cols: Sequence[str] = ("strategy",),
    keep: RowFilter | None = None,
) -> Columns:
    """Read a CSV with a header into {column: np.array}; text columns stay strings, the others
    become floats (unparsable cells nan; see ``csvio.numeric_column``)."""
    cols = read_columns(path, required, keep)
    out: Columns = {}
    for c in required:
        if c in text_cols:
            out[c] = np.array(cols[c], dtype=object)
        else:
            out[c] = np.array(numeric_column(path, c, cols[c]), dtype=float)
    return out
