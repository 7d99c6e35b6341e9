#!/usr/bin/env python3
"""The table of bench/dem-vs-liggghts/run.sh from its `code case=.. threads=..` lines, with the
ratio to LIGGGHTS on one rank for the same case; last line `ratio_1thread=X ratio_2threads=Y`
(tablet case). usage: report.py RESULTS.txt"""
import sys


def main():
    rows = []
    for line in open(sys.argv[1]):
        words = line.split()
        if not words or words[0] not in ("pancoat", "liggghts"):
            continue
        row = dict(w.split("=", 1) for w in words[1:])
        row["code"] = words[0]
        rows.append(row)
    base = {r["case"]: float(r["sphere_steps_per_s"]) for r in rows if r["code"] == "liggghts" and r["threads"] == "1"}
    print("| code | case | threads / ranks | wall s | CPU s | sphere-steps/s | contacts | ratio to LIGGGHTS 1 rank |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    ratios = {}
    for r in rows:
        rate = float(r["sphere_steps_per_s"])
        ratio = rate / base[r["case"]] if r["case"] in base else float("nan")
        if r["code"] == "pancoat" and r["case"] == "tablets":
            ratios[r["threads"]] = ratio
        print("| %s | %s | %s | %s | %s | %.3e | %s | %.2f |" % (r["code"], r["case"], r["threads"], r["wall_s"],
              r["cpu_s"], rate, r["contacts"], ratio))
    print("ratio_1thread=%.2f ratio_2threads=%.2f" % (ratios.get("1", float("nan")), ratios.get("2", float("nan"))))


if __name__ == "__main__":
    main()
