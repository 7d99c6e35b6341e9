#!/usr/bin/env python3
"""The table of bench/dem-vs-liggghts/run.sh from its `code case=.. threads=..` lines: per row the
ratio to LIGGGHTS on one rank for the same case, and the ratio to the fastest other code (LIGGGHTS or
LAMMPS) on at most as many cores. The last line is `ratio_1thread=X ratio_2threads=Y` for the tablet
case: pancoat on one thread over LIGGGHTS on one rank, and pancoat on two threads over the best of
LIGGGHTS and LAMMPS on one or two ranks. usage: report.py RESULTS.txt"""
import sys

CODES = ("pancoat", "liggghts", "lammps")


def rows_of(path):
    rows = []
    for line in open(path):
        words = line.split()
        if not words or words[0] not in CODES:
            continue
        row = dict(w.split("=", 1) for w in words[1:])
        row["code"] = words[0]
        row["rate"] = float(row["sphere_steps_per_s"])
        row["cores"] = int(row["threads"])
        rows.append(row)
    return rows


def best_other(rows, case, cores):
    """The fastest row of another code for `case` on at most `cores` cores."""
    others = [r for r in rows if r["code"] != "pancoat" and r["case"] == case and r["cores"] <= cores]
    return max(others, key=lambda r: r["rate"], default=None)


def main():
    rows = rows_of(sys.argv[1])
    base = {r["case"]: r["rate"] for r in rows if r["code"] == "liggghts" and r["cores"] == 1}
    print("| code | case | threads / ranks | wall s | CPU s | sphere-steps/s | contacts | ratio to LIGGGHTS 1 rank"
          " | ratio to the best other code on as many cores |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    ratio_1, ratio_2 = float("nan"), float("nan")
    for r in rows:
        to_liggghts = r["rate"] / base[r["case"]] if r["case"] in base else float("nan")
        best = best_other(rows, r["case"], r["cores"]) if r["code"] == "pancoat" else None
        to_best = "%.2f (%s, %d)" % (r["rate"] / best["rate"], best["code"], best["cores"]) if best else ""
        if r["code"] == "pancoat" and r["case"] == "tablets":
            if r["cores"] == 1:
                ratio_1 = to_liggghts
            elif r["cores"] == 2 and best:
                ratio_2 = r["rate"] / best["rate"]
        print("| %s | %s | %s | %s | %s | %.3e | %s | %.2f | %s |" % (r["code"], r["case"], r["threads"], r["wall_s"],
              r["cpu_s"], r["rate"], r["contacts"], to_liggghts, to_best))
    print("ratio_1thread=%.2f ratio_2threads=%.2f" % (ratio_1, ratio_2))


if __name__ == "__main__":
    main()
