"""A batch's rows on disk: a Parquet dataset (a folder of part files) that grows as the jobs
finish and that a rerun resumes.

Each part file is written under a hidden temporary name (``.part-...parquet.tmp``, which
Parquet readers skip), one row group per chunk of finished jobs, and renamed to
``part-<session>-<n>.parquet`` when complete: every ``COMMIT_SECONDS``, at the end, and when
the batch stops early (Ctrl-C, an exception). So the folder only ever holds whole files; a
process killed outright loses at most the part it had not yet renamed, whose temporary file
the next run deletes.

Every row carries ``job`` (the job's index in the batch) and ``job_key`` (a digest of the
job's contents, :func:`job_key`): a rerun skips a job whose index and key are on disk, and
refuses one whose index is on disk with another key (another study in the same folder).
Needs pyarrow."""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import os
import time
import types
import uuid
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Tuple, cast

import numpy as np

if TYPE_CHECKING:
    import pandas as pd

#: s between two renames of the part being written: what a process killed outright
#: (SIGKILL, power loss) can lose; Ctrl-C and exceptions lose nothing that finished.
COMMIT_SECONDS = 10.0

#: The columns every row has, before the metrics: the job's index, its digest.
INDEX, KEY, ERROR = "job", "job_key", "error"


def _pyarrow() -> Any:
    try:
        import pyarrow
        import pyarrow.parquet  # noqa: F401  (the submodule, used as pyarrow.parquet)
    except ImportError as e:  # pragma: no cover - a dependency of hydrolink (and rerun-sdk)
        raise ImportError('out=: writing a batch to Parquet needs pyarrow: pip install pyarrow') from e
    return pyarrow


# --- the job's digest --------------------------------------------------------------------

_PLAIN = (float, int, str, bytes, bool, type(None))


def _canon(x: object, memo: Dict[int, Tuple[object, object]], depth: int = 0) -> object:
    """A nested tuple of plain values that equal jobs share and different ones do not:
    numbers by repr (exact), arrays by dtype, shape and bytes, dicts sorted, functions and
    classes by name, other objects by what they pickle to (their class and constructor
    arguments), independent of object identity (unlike pickle's bytes)."""
    if depth > 50:
        raise ValueError("nested more than 50 levels deep")
    if isinstance(x, np.generic):
        return ("np", x.dtype.str, repr(x.item()))
    if type(x) in _PLAIN:  # exact: floats by their shortest repr, True != 1 != 1.0 != "1"
        return repr(x)
    if type(x) in (tuple, list) and all(type(v) in _PLAIN for v in x):  # type: ignore[attr-defined]
        return (type(x).__name__, repr(x))
    hit = memo.get(id(x))
    if hit is not None and hit[0] is x:  # shared by many jobs of a chunk (one road): once
        return hit[1]
    out: object
    if type(x).__name__ == "Config" and hasattr(x, "as_dict") and "..." not in (text := repr(x.as_dict())):
        # hl.Config: its fields' repr is exact (floats, tuples of them, strings and the damper
        # and compressible dataclasses, whose reprs show every field) and 3x cheaper than the
        # generic walk below; "..." would be a truncated array: the walk then.
        out = ("Config", repr(getattr(x, "_preset", None)), text)
    elif isinstance(x, np.ndarray):
        out = ("ndarray", x.dtype.str, x.shape, hashlib.blake2b(np.ascontiguousarray(x).tobytes(), digest_size=16).hexdigest())
    elif type(x) is dict and all(type(k) is str and type(v) in _PLAIN for k, v in x.items()):
        out = ("dict", repr(sorted(x.items())))
    elif isinstance(x, Mapping):
        items = [(k if type(k) is str else repr(_canon(k, memo, depth + 1)),
                  repr(v) if type(v) in _PLAIN else _canon(v, memo, depth + 1)) for k, v in x.items()]
        out = ("dict", tuple(sorted(items, key=lambda kv: kv[0])))
    elif isinstance(x, (list, tuple)):
        out = (type(x).__name__, tuple(_canon(v, memo, depth + 1) for v in x))
    elif isinstance(x, (type, types.FunctionType, types.BuiltinFunctionType)):
        out = ("global", getattr(x, "__module__", ""), getattr(x, "__qualname__", repr(x)))
    else:
        reduced = x.__reduce_ex__(4)  # TypeError: cannot be pickled
        if isinstance(reduced, str):  # a module-level global
            out = ("global", type(x).__module__, reduced)
        else:
            out = ("reduce", _canon(reduced[0], memo, depth + 1), _canon(reduced[1], memo, depth + 1),
                   _canon(reduced[2] if len(reduced) > 2 else None, memo, depth + 1))
    memo[id(x)] = (x, out)  # the object kept alive with its entry: its id is not reused meanwhile
    return out


def job_key(job: Mapping[str, object], memo: Optional[Dict[int, Tuple[object, object]]] = None) -> str:
    """A 32-hex-digit digest of a job's contents (its keys and values, the configuration by
    its fields, inputs by how they were built): equal for equal jobs in any process.
    ``memo`` shares the digests of objects common to several jobs (valid while they live).
    ValueError if a value cannot be described (an object that does not pickle)."""
    try:
        canon = _canon(job, {} if memo is None else memo)
    except (TypeError, ValueError, AttributeError) as e:
        raise ValueError(f"out: the job cannot be recognised again on a rerun ({e})") from None
    return hashlib.blake2b(repr(canon).encode(), digest_size=16).hexdigest()


# --- what is on disk ---------------------------------------------------------------------

def _check_path(out: object) -> Path:
    if not isinstance(out, (str, os.PathLike)):
        raise ValueError(f"out: expected a path (str or os.PathLike) of a Parquet dataset folder, got {out!r}")
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise ValueError(f"out: {str(path)!r} is a file; expected a Parquet dataset folder (a batch writes its rows as "
                         f"part files inside it), or a path that does not exist yet")
    return path


def _parts(path: Path) -> List[Path]:
    return sorted(p for p in path.glob("*.parquet") if p.is_file() and not p.name.startswith((".", "_")))


def keys_array(keys: Sequence[str]) -> "np.ndarray[Any, np.dtype[np.void]]":
    """Hex digests as 16-byte values (np.void: "S16" would drop a digest's trailing zero bytes)."""
    return np.frombuffer(b"".join(bytes.fromhex(k) for k in keys), dtype="V16").copy()


@dataclasses.dataclass
class Done:
    """The jobs on disk: their indices (sorted) and keys, 16 bytes + 8 a job."""

    index: "np.ndarray[Any, np.dtype[np.int64]]"
    key: "np.ndarray[Any, np.dtype[np.void]]"

    def __len__(self) -> int:
        return int(self.index.size)

    def lookup(self, i: int) -> Optional[str]:
        """The key on disk of job ``i`` (None: not on disk)."""
        k = int(np.searchsorted(self.index, i))
        if k < self.index.size and int(self.index[k]) == i:
            return bytes(self.key[k]).hex()
        return None


def read_done(out: object) -> Done:
    """The (index, key) of every job in the dataset ``out`` (none if it does not exist)."""
    path = _check_path(out)
    idx: List["np.ndarray[Any, np.dtype[np.int64]]"] = []
    keys: List[Any] = []
    if path.is_dir():
        pa = _pyarrow()
        for part in _parts(path):
            t = pa.parquet.read_table(part, columns=[INDEX, KEY])
            idx.append(np.asarray(t.column(INDEX).to_numpy(), dtype=np.int64))
            keys.append(keys_array(t.column(KEY).to_pylist()))
    index = np.concatenate(idx) if idx else np.zeros(0, np.int64)
    key = np.concatenate(keys) if keys else np.zeros(0, "V16")
    order = np.argsort(index, kind="stable")
    return Done(index[order], key[order])


def read(out: object) -> pd.DataFrame:
    """The dataset ``out`` as a pandas DataFrame, one row per job sorted by ``job``: the
    ``job`` and ``job_key`` columns, the metrics, and only if a job failed an ``error`` column
    ("" for the jobs that ran, "<kind>: <message>" for those that failed), as
    hl.batch.table. The part files' schemas are unified (a column missing in one part is
    null there; an int column in one part and float in another is float)."""
    path = _check_path(out)
    if not path.is_dir():
        raise ValueError(f"out: {str(path)!r} does not exist; expected a folder written by hl.run_batch(..., out=...)")
    pa = _pyarrow()
    tables = [pa.parquet.read_table(p) for p in _parts(path)]
    if not tables:
        import pandas as pd

        return pd.DataFrame({INDEX: np.zeros(0, np.int64), KEY: np.zeros(0, object)})
    table = pa.concat_tables(tables, promote_options="permissive")
    df = table.to_pandas().sort_values(INDEX, kind="stable").reset_index(drop=True)
    if ERROR in df.columns:
        df[ERROR] = df[ERROR].fillna("")
        if not (df[ERROR] != "").any():
            df = df.drop(columns=[ERROR])
        else:
            df = df[[c for c in df.columns if c != ERROR] + [ERROR]]
    return cast("pd.DataFrame", df)


# --- writing -----------------------------------------------------------------------------

class Writer:
    """Rows into the dataset ``out``: :meth:`add` buffers them, :meth:`flush` writes the
    buffer as one row group of the part being written (renamed into place every
    ``COMMIT_SECONDS``), :meth:`close` renames the last part. ``name``: the part file's
    name (else part-<session>-<n>.parquet, a new one every commit)."""

    def __init__(self, out: object, name: Optional[str] = None, commit_seconds: float = COMMIT_SECONDS) -> None:
        self.path = _check_path(out)
        self.path.mkdir(parents=True, exist_ok=True)
        self._pa = _pyarrow()
        self._name = name
        self._session = f"{time.strftime('%Y%m%dT%H%M%S')}-{uuid.uuid4().hex[:8]}"
        self._seq = 0
        self._commit_seconds = commit_seconds
        self._rows: List[Dict[str, object]] = []
        self._writer: Any = None
        self._schema: Any = None
        self._tmp: Optional[Path] = None
        self._opened = 0.0
        self._final = self.path
        self._pending = 0
        self.written = 0  #: rows in committed part files

    @staticmethod
    def remove_stale(out: object) -> None:
        """Delete the temporary part files a killed run left (never readable: no footer)."""
        path = _check_path(out)
        if path.is_dir():
            for p in path.glob(".part-*.parquet.tmp"):
                with contextlib.suppress(FileNotFoundError):
                    p.unlink()

    def add(self, index: int, key: str, row: Optional[Mapping[str, object]], error: str = "") -> None:
        """One job's row: its metrics (None for a failed job) and its error ("" if it ran)."""
        entry: Dict[str, object] = {INDEX: index, KEY: key}
        if row is not None:
            for name in row:
                if name in (INDEX, KEY, ERROR):
                    raise ValueError(f"metrics: the column name {name!r} is the batch file's own "
                                     f"({INDEX}, {KEY}, {ERROR}); rename that metric")
            entry.update(row)
        entry[ERROR] = error
        self._rows.append(entry)

    def flush(self) -> None:
        """The buffered rows as one row group; the part is renamed into place when it has
        been open for ``commit_seconds``."""
        if self._rows:
            names = list(dict.fromkeys(name for row in self._rows for name in row))  # every row's (a failed job has
            # no metrics; from_pylist would take the first row's names alone)
            table = self._pa.Table.from_pydict({n: [row.get(n) for row in self._rows] for n in names})
            self._rows = []
            if self._writer is not None:
                table = self._conform(table)
            if self._writer is None:  # a new part (the first, or the schema changed)
                self._open(table.schema)
            self._writer.write_table(table)
            self._pending += table.num_rows
        if self._writer is not None and time.monotonic() - self._opened >= self._commit_seconds:
            self._commit()

    def close(self) -> None:
        """Write what is buffered and rename the last part into place."""
        try:
            self.flush()
        finally:
            self._commit()

    def _conform(self, table: Any) -> Any:
        """``table`` in the open part's schema; if it cannot be (a new column, a type that
        does not cast), the open part is committed and ``table`` returned as it is: a new
        part follows with its schema."""
        pa = self._pa
        names = set(self._schema.names)
        if set(table.schema.names) <= names:
            cols = []
            for field in self._schema:
                if field.name in table.schema.names:
                    cols.append(table.column(field.name))
                else:
                    cols.append(pa.nulls(table.num_rows, field.type))
            try:
                return pa.Table.from_arrays(cols, names=self._schema.names).cast(self._schema)
            except (pa.ArrowInvalid, pa.ArrowNotImplementedError, pa.ArrowTypeError):
                pass
        self._commit()
        return table

    def _open(self, schema: Any) -> None:
        self._schema = schema
        final = self._final_name()
        self._tmp = self.path / f".{final}.tmp"
        self._final = self.path / final
        self._writer = self._pa.parquet.ParquetWriter(str(self._tmp), schema)
        self._opened = time.monotonic()
        self._pending = 0

    def _final_name(self) -> str:
        if self._name is not None:
            return self._name if self._seq == 0 else f"{Path(self._name).stem}-{self._seq}.parquet"
        return f"part-{self._session}-{self._seq:05d}.parquet"

    def _commit(self) -> None:
        if self._writer is None:
            return
        writer, tmp = self._writer, self._tmp
        self._writer = None
        assert tmp is not None
        try:
            writer.close()
            with open(tmp, "rb") as f:
                os.fsync(f.fileno())
            os.replace(tmp, self._final)
        except BaseException:
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()
            raise
        self._seq += 1
        self.written += self._pending


__all__ = ["COMMIT_SECONDS", "Done", "Writer", "job_key", "read", "read_done"]
