"""Results files in the formats users load: CSV (the default), MAT and Parquet.

Every run streams its rows to results.csv, the run's journal, whose durability
bound is the CSV observer's (observers.py). A run that ends with another
format asked for (``[output] format``, ``run --format``) writes that file from
the journal and removes the journal: MAT and Parquet are written whole, so a
run killed before its end leaves the CSV it had journalled, not a MAT or
Parquet file; a run that fails leaves its CSV too, as every failed run does.

* MAT: the trajectory layout of Dymola's dsres files, which OpenModelica and
  OMSimulator also write and DyMat, ModelicaRes and Dymola's dymload read:
  MATLAB v4, ``Aclass = [Atrajectory, 1.1, , binTrans]``; ``name``,
  ``description`` and ``dataInfo`` one column per variable; ``data_1`` the time
  span; ``data_2`` one row per variable, time first. Only numbers fit: String
  columns are left out (Booleans are 0/1, Enumerations their values).
* Parquet (the ``parquet`` extra, pyarrow): one column per signal, each
  field's metadata holding its unit; the schema's metadata holds the sidecar
  (results.meta.json: units and provenance) as JSON under ``auv_cosim``.

`read_results` reads any of the three back as a pandas DataFrame indexed by
time, with the units in ``df.attrs["units"]``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..errors import UserError
from .metadata import read_metadata

SUFFIXES = {"csv": ".csv", "mat": ".mat", "parquet": ".parquet"}
METADATA_KEY = b"auv_cosim"  # of the Parquet schema: the sidecar as JSON
_MAT_CLASS = ["Atrajectory", "1.1", "", "binTrans"]


def results_path(csv: Path, fmt: str) -> Path:
    """Where the results of the run journalled in `csv` end up in format `fmt`."""
    return csv.with_suffix(SUFFIXES[fmt])


def convert(csv: Path, fmt: str) -> Path:
    """Write the journal `csv` as `fmt` beside it and remove the journal; the path written."""
    if fmt == "csv":
        return csv
    target = results_path(csv, fmt)
    frame = read_results(csv)
    partial = target.with_name(f".{target.name}.partial")  # renamed into place: never half a file
    (_write_mat if fmt == "mat" else _write_parquet)(frame, read_metadata(csv) or {}, partial)
    partial.replace(target)
    csv.unlink()
    return target


def read_results(path: Path) -> Any:
    """A results file (.csv, .mat or .parquet) as a DataFrame indexed by time; units in attrs["units"]."""
    path = Path(path)
    if not path.is_file():
        raise UserError(f"{path}: no such results file")
    reader = _READERS.get(path.suffix.lower())
    if reader is None:
        raise UserError(f"{path}: unknown results format {path.suffix!r}; give a .csv, .mat or .parquet file")
    frame = reader(path)
    if "units" not in frame.attrs:
        meta = read_metadata(path.with_suffix(".csv")) or {}
        frame.attrs["units"] = {name: column.get("unit") or "" for name, column in meta.get("columns", {}).items()
                                if name != "time"}
    return frame


def _read_csv(path: Path) -> Any:
    import pandas as pd

    try:
        return pd.read_csv(path, index_col="time")
    except (ValueError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise UserError(f"{path}: not a results CSV (header time,component.variable,...): {exc}") from None


def _write_mat(frame: Any, meta: dict[str, Any], path: Path) -> None:
    import numpy as np
    from scipy.io import savemat

    numeric = [name for name in frame.columns if frame[name].dtype.kind in "biuf"]
    names = ["time", *numeric]
    columns = meta.get("columns", {})
    descriptions = [_mat_description(columns.get(name, {})) for name in names]
    time = frame.index.to_numpy(dtype=float)
    data_2 = np.vstack([time, *(frame[name].to_numpy(dtype=float) for name in numeric)])
    # dataInfo per variable: matrix (0 = the abscissa, 2 = data_2), column (1-based), interpolation
    # (0: linear), outside the time span (-1: undefined)
    info = [[0, 1, 0, -1], *([2, j, 0, -1] for j in range(2, len(names) + 1))]
    savemat(path, {"Aclass": _char_rows(_MAT_CLASS), "name": _char_columns(names),
                   "description": _char_columns(descriptions),
                   "dataInfo": np.ascontiguousarray(np.array(info, dtype=np.int32).T),
                   "data_1": np.array([[time[0], time[-1]]]) if len(time) else np.zeros((1, 2)),
                   "data_2": data_2}, format="4")


def _mat_description(column: dict[str, Any]) -> str:
    """Dymola's convention: the description, then the unit in brackets."""
    text, unit = column.get("description") or "", column.get("unit") or ""
    return f"{text} [{unit}]".strip() if unit else text


def _char_rows(texts: list[str]) -> Any:
    import numpy as np

    width = max(1, *(len(t) for t in texts))
    return np.array([list(t.ljust(width)) for t in texts])


def _char_columns(texts: list[str]) -> Any:
    import numpy as np

    return np.ascontiguousarray(_char_rows(texts).T)  # binTrans: one text per column


def _read_mat(path: Path) -> Any:
    import pandas as pd
    from scipy.io import loadmat

    try:
        mat = loadmat(path, chars_as_strings=False)
        layout = ["".join(row).strip() for row in mat["Aclass"]]
        transposed = layout[3:4] == ["binTrans"]
        names, descriptions = (_mat_texts(mat[key], transposed) for key in ("name", "description"))
        info = mat["dataInfo"].T if transposed else mat["dataInfo"]
        data = {k: (mat[f"data_{k}"] if transposed else mat[f"data_{k}"].T) for k in (1, 2) if f"data_{k}" in mat}
    except (KeyError, ValueError, TypeError, IndexError) as exc:
        raise UserError(f"{path}: not a trajectory MAT file (Aclass, name, dataInfo, data_2, as Dymola and "
                        f"OpenModelica write): {exc}") from None
    time = data[2][0]
    columns, units = {}, {}
    for name, description, (matrix, column, *_) in zip(names, descriptions, info):
        if matrix == 0:
            continue
        values = data[matrix][abs(column) - 1] * (1 if column > 0 else -1)
        columns[name] = values if matrix == 2 else [values[0]] * len(time)
        units[name] = description.rpartition("[")[2].rstrip("]") if description.endswith("]") else ""
    frame = pd.DataFrame(columns, index=pd.Index(time, name="time"))
    frame.attrs["units"] = units
    return frame


def _mat_texts(chars: Any, transposed: bool) -> list[str]:
    return ["".join(row).rstrip() for row in (chars.T if transposed else chars)]


def _write_parquet(frame: Any, meta: dict[str, Any], path: Path) -> None:
    pa, pq = _pyarrow()
    table = pa.Table.from_pandas(frame.reset_index(), preserve_index=False)
    columns = meta.get("columns", {})
    fields = [field.with_metadata({"unit": columns.get(field.name, {}).get("unit") or ""}) for field in table.schema]
    schema = pa.schema(fields, metadata={**(table.schema.metadata or {}), METADATA_KEY: json.dumps(meta)})
    pq.write_table(table.cast(schema), path)


def _read_parquet(path: Path) -> Any:
    _, pq = _pyarrow()
    try:
        table = pq.read_table(path)
    except OSError as exc:
        raise UserError(f"{path}: not a Parquet file: {exc}") from None
    frame = table.to_pandas().set_index("time")
    frame.attrs["units"] = {field.name: (field.metadata or {}).get(b"unit", b"").decode()
                            for field in table.schema if field.name != "time"}
    meta = (table.schema.metadata or {}).get(METADATA_KEY)
    if meta is not None:
        frame.attrs["meta"] = json.loads(meta)
    return frame


def _pyarrow() -> tuple[Any, Any]:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise UserError("Parquet needs pyarrow: pip install 'auv-cosim[parquet]'") from None
    return pa, pq


_READERS = {".csv": _read_csv, ".mat": _read_mat, ".parquet": _read_parquet}
