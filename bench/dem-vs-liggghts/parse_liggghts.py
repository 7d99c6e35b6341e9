#!/usr/bin/env python3
"""Medians of the timed LIGGGHTS runs of one case folder: `Loop time` (wall), CPU from
/usr/bin/time (user + sys of the whole run, scaled to the timed segment by the Loop time's
share of the wall time), sphere-steps/s, mean contacts (the thermo column v_ncont of the timed
segment). usage: parse_liggghts.py CASE OUTDIR REPEATS; prints one `liggghts case=..` line."""
import re
import statistics
import sys


def one(log_path, time_path):
    text = open(log_path).read()
    timed = text.split("MEASURE_START", 1)[1]
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", timed)
    wall, procs, steps, atoms = float(loop.group(1)), int(loop.group(2)), int(loop.group(3)), int(loop.group(4))
    contacts = []
    for line in timed[:loop.start()].splitlines():
        fields = line.split()
        if len(fields) == 8 and all(re.fullmatch(r"[-+0-9.eE]+", f) for f in fields):
            contacts.append(float(fields[6]))
    times = dict(re.findall(r"(wall|user|sys)=([0-9.]+)", open(time_path).read()))
    total_wall = float(times["wall"])
    cpu = (float(times["user"]) + float(times["sys"])) * wall / total_wall if total_wall > 0 else float("nan")
    return wall, cpu, atoms * steps / wall, statistics.mean(contacts) if contacts else float("nan"), procs, steps


def main():
    case, out, repeats = sys.argv[1], sys.argv[2], int(sys.argv[3])
    runs = [one(f"{out}/log.real", f"{out}/time.real")]
    runs += [one(f"{out}/log.real{k}", f"{out}/time.real{k}") for k in range(2, repeats + 1)]
    med = lambda i: statistics.median(r[i] for r in runs)
    print("liggghts case=%s threads=%d wall_s=%.3f cpu_s=%.3f sphere_steps_per_s=%.4e contacts=%.0f steps=%d repeats=%d"
          % (case, runs[0][4], med(0), med(1), med(2), med(3), runs[0][5], len(runs)))


if __name__ == "__main__":
    main()
