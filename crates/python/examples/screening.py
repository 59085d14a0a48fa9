"""Screening a line's crossings: an inventory CSV (crossing type, speed, trains per day and night,
soil class, nearest building and its distance) → a ranked table of the predicted metric, the
verdict and the margin per building, the runs spread over a Dask cluster.

    python screening.py inventory.csv                # a LocalCluster with two worker processes
    python screening.py inventory.csv --scheduler tcp://host:8786

The metric is FTA 2018's L_V,max [VdB re 1 µin/s] with its ground-borne vibration criterion
(frequent events); the table is ranked by margin, worst first (margin < 0: the limit is exceeded).
"""

from __future__ import annotations

import argparse
import csv
from typing import Any, Dict, List

import crossvib
import crossvib.study

#: Soil classes of the inventory → the preset whose ground profile they take.
SOILS = {"soft": "soil-soft", "reference": "reference", "stiff": "soil-stiff", "homogeneous": "soil-homogeneous"}
#: The criterion ranked on (the metric's key and the check, as in the Results' assessment).
METRIC = "fta_lv_max_vdb"


def scenario(row: Dict[str, str]) -> Dict[str, Any]:
    """The scenario of one inventory row: the crossing's preset with the row's speed, traffic,
    soil and distance."""
    s = crossvib.preset(row["type"])
    soil = crossvib.preset(SOILS[row["soil"]])
    s["soil"], s["soil_base"] = soil["soil"], soil["soil_base"]
    s["speed"] = float(row["speed_kmh"]) / 3.6
    s["assessment"]["passages_day"] = float(row["trains_day"])
    s["assessment"]["passages_night"] = float(row["trains_night"])
    s["receiver"]["distance"] = float(row["distance_m"])
    return s


def read_inventory(path: str) -> List[Dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def screen(rows: List[Dict[str, str]], client=None):
    """The ranked table (a pandas DataFrame): one row per building, worst margin first."""
    import pandas as pd

    results = crossvib.study.run_many([scenario(r) for r in rows], client=client)
    table = []
    for row, r in zip(rows, results):
        a = r.assessment or {"criteria": []}
        c = next(c for c in a["criteria"] if c["metric"] == METRIC)
        table.append({
            "building": row["building"],
            "crossing": row["crossing"],
            "distance_m": float(row["distance_m"]),
            "metric": METRIC,
            "value": c["value"],
            "unit": c["unit"],
            "limit": c["limit"],
            "verdict": c["verdict"],
            "margin_db": c["margin"],
            "met": c["met"],
        })
    frame = pd.DataFrame(table).sort_values("margin_db", kind="stable").reset_index(drop=True)
    frame.index += 1
    return frame


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("inventory")
    p.add_argument("--scheduler", help="a Dask scheduler's address (default: a LocalCluster of two worker processes)")
    p.add_argument("-o", "--output", help="write the ranked table as CSV")
    args = p.parse_args()
    from distributed import Client, LocalCluster

    rows = read_inventory(args.inventory)
    if args.scheduler:
        with Client(args.scheduler) as client:
            table = screen(rows, client)
    else:
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster, Client(cluster) as client:
            table = screen(rows, client)
    if args.output:
        table.to_csv(args.output, index_label="rank")
    print(table.to_string())


if __name__ == "__main__":
    main()
