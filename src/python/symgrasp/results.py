"""A `bench run` output folder as pandas DataFrames (docs/RESULTS.md, docs/PYTHON.md).

``load(out_dir)`` returns a dict of DataFrames, one per table of the folder:

- one per ``<experiment>.csv`` (and any other CSV at the folder's top level), keyed by the file's
  stem (``"table1"``, ``"accuracy"``, ...): one row per trial (Table II: per execution and judge),
  columns as written, the last two ``status`` and ``reason``; an empty cell ("not computed") is NaN;
- ``"records"``: results.json's records (the same rows, every column the experiment set);
- ``"summaries"``: results.json's summaries, columns key, group, metric, stat, value, count
  (``group/metric/stat`` keys such as ``all/accuracy_mm/mean``; null values are NaN).

Column names carry their units (``accuracy_mm``, ``plan_ms``, ``fscore_5mm``, docs/CONVENTIONS.md §1).
``load_json(out_dir)`` returns results.json as a dict (run, config, counts, libraries, ...).
"""

import json
import os

import pandas as pd

__all__ = ["load", "load_json"]


def load_json(out_dir):
    """results.json of a `bench run` output folder, as a dict."""
    path = os.path.join(os.fspath(out_dir), "results.json")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: no results.json (is {os.fspath(out_dir)} the --out folder of a bench run?)")
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def load(out_dir):
    """The tables of a `bench run` output folder: {name: pandas.DataFrame} (see the module's doc)."""
    folder = os.fspath(out_dir)
    doc = load_json(folder)
    tables = {}
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if name.endswith(".csv") and os.path.isfile(path):
            # Text columns (object, location, status, reason, ...) stay text; empty cells are NaN.
            tables[name[:-4]] = pd.read_csv(path, keep_default_na=False, na_values=[""])
    tables["records"] = pd.DataFrame.from_records(doc.get("records", []))
    summaries = pd.DataFrame.from_records(doc.get("summaries", []),
                                          columns=["key", "group", "metric", "stat", "value", "count"])
    summaries["value"] = pd.to_numeric(summaries["value"], errors="coerce")
    tables["summaries"] = summaries
    return tables
