#!/usr/bin/env python3
"""Medians of timed LIGGGHTS or LAMMPS runs: `Loop time` of the segment after MEASURE_START (wall),
CPU from /usr/bin/time (user + sys of the whole run, every rank, scaled to the timed segment by the
Loop time's share of the wall time), sphere-steps/s, and mean contacts (the thermo column `ncont`
(LIGGGHTS) or `v_ncont` (LAMMPS) of the timed segment: sphere pairs only).
usage: parse_engine.py CODE CASE LOG:TIME [LOG:TIME ...]; prints one `CODE case=.. threads=..` line,
where threads is the number of MPI ranks the log names."""
import re
import statistics
import sys


def contacts_of(segment):
    """The mean of the contact column over the thermo lines of `segment`."""
    column, values = None, []
    for line in segment.splitlines():
        fields = line.split()
        if fields[:1] == ["Step"]:
            names = fields
            column = next((k for k, f in enumerate(names) if f in ("ncont", "v_ncont")), None)
            continue
        if column is not None and len(fields) == len(names) and all(re.fullmatch(r"[-+0-9.eE]+", f) for f in fields):
            values.append(float(fields[column]))
    return statistics.mean(values) if values else float("nan")


def one(log_path, time_path):
    text = open(log_path).read()
    if "MEASURE_START" not in text:
        sys.exit(f"parse_engine.py: {log_path} has no MEASURE_START (the run did not reach its timed segment)")
    timed = text.split("MEASURE_START", 1)[1]
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", timed)
    wall, procs, steps, atoms = float(loop.group(1)), int(loop.group(2)), int(loop.group(3)), int(loop.group(4))
    times = dict(re.findall(r"(wall|user|sys)=([0-9.]+)", open(time_path).read()))
    total_wall = float(times["wall"])
    cpu = (float(times["user"]) + float(times["sys"])) * wall / total_wall if total_wall > 0 else float("nan")
    return wall, cpu, atoms * steps / wall, contacts_of(timed[:loop.start()]), procs, steps


def main():
    code, case, pairs = sys.argv[1], sys.argv[2], sys.argv[3:]
    runs = [one(*p.split(":", 1)) for p in pairs]
    med = lambda i: statistics.median(r[i] for r in runs)
    print("%s case=%s threads=%d wall_s=%.3f cpu_s=%.3f sphere_steps_per_s=%.4e contacts=%.0f steps=%d repeats=%d"
          % (code, case, runs[0][4], med(0), med(1), med(2), med(3), runs[0][5], len(runs)))


if __name__ == "__main__":
    main()
