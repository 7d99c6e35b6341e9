#!/usr/bin/env python3
"""The study's interpolated optimum spray angle at the study's stiffness, from a quick-preset
reproduction and the quick-vs-study pairs.

`pancoat reproduce` runs the quick preset (contact stiffness x 1e-3). Its thickness ratios at 30
and 60 degrees carry an offset against the study's stiffness, which the pairs of
validation/quick_vs_study_series.sh measure bed by bed (the quick ratio minus the study ratio of
the same settled bed, over all frames). The study's stiffness ratio of a bed is the quick ratio
less that offset, and the study's optimum is where the line through the two ratios crosses 1
(Section 4.2's linear interpolation):

    angle = 30 + 30 (1 - r30) / (r60 - r30)   degrees,  r = mean quick ratio - mean offset.

The interval is a bootstrap over both samples at once: the reproduction's replicas drawn with
replacement (each replica's two ratios together, so that a bed's 30 and 60 degree ratios move
together) and the pairs drawn with replacement (each pair's two offsets together), 20,000 draws
from a fixed seed; the 2.5 and 97.5 percentiles of the crossing are the 95 % interval. The same
bootstrap without the offsets gives the quick preset's own crossing, for comparison with
reproduction.md's paired standard error.

usage: optimum_at_study_stiffness.py REPRODUCTION_JSON PAIRS_DIR [SHAPE]
   REPRODUCTION_JSON: DIR/reproduction.json of `pancoat reproduce --replicas N` (N >= 2)
   PAIRS_DIR: validation/quick_vs_study_beds (folders SHAPE-sSEED-quick and SHAPE-sSEED-study)
   SHAPE: default flat
Prints a markdown table; exit 2 on bad input.
"""
import json
import os
import pathlib
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from quick_vs_study import load_run, paired_values  # noqa: E402

DRAWS = 20000
SEED = 20261225


def crossing(r30, r60):
    """Where the line through (30, r30) and (60, r60) crosses 1, degrees (None when flat)."""
    if r60 == r30:
        return None
    return 30.0 + 30.0 * (1.0 - r30) / (r60 - r30)


def replica_ratios(reproduction, shape):
    """Each replica's (ratio at 30 deg, ratio at 60 deg) of `shape` in reproduction.json."""
    rows = {row["spray_angle_deg"]: row for row in reproduction["rows"] if row["shape"] == shape}
    if 30.0 not in rows or 60.0 not in rows:
        raise ValueError("no %s rows at 30 and 60 degrees" % shape)
    at30 = [r for r, _ in rows[30.0]["replica_thickness_ratios"]]
    at60 = [r for r, _ in rows[60.0]["replica_thickness_ratios"]]
    if len(at30) < 2 or len(at30) != len(at60):
        raise ValueError("the %s rows need the ratios of two replicas or more "
                         "(pancoat reproduce --replicas N)" % shape)
    return list(zip(at30, at60))


def pair_offsets(pairs_dir, shape):
    """Each pair's (offset at 30 deg, offset at 60 deg): quick minus study, all frames, as
    quick_vs_study.py pairs and reads them."""
    keys = ["thickness ratio at %g deg, all frames" % angle for angle in (30, 60)]
    offsets = []
    for quick in sorted(pairs_dir.glob("%s-s*-quick" % shape)):
        study = quick.with_name(quick.name[:-len("quick")] + "study")
        if not all((d / f).exists() for d in (quick, study) for f in ("bed.json", "sweep.json")):
            continue
        offset = {name: a - b for name, a, b, _ in paired_values(load_run(quick), load_run(study))}
        if all(key in offset for key in keys):
            offsets.append(tuple(offset[key] for key in keys))
    return offsets


def mean_pair(pairs):
    n = len(pairs)
    return sum(a for a, _ in pairs) / n, sum(b for _, b in pairs) / n


def bootstrap(replicas, offsets, draws=DRAWS, seed=SEED):
    """The crossing at the study's stiffness for `draws` resamples of both samples (offsets
    None: the quick preset's own crossing), sorted; resamples with no crossing are left out."""
    rng = random.Random(seed)
    out = []
    for _ in range(draws):
        r30, r60 = mean_pair([rng.choice(replicas) for _ in replicas])
        d30, d60 = (0.0, 0.0) if offsets is None else mean_pair(
            [rng.choice(offsets) for _ in offsets])
        angle = crossing(r30 - d30, r60 - d60)
        if angle is not None:
            out.append(angle)
    out.sort()
    return out


def percentile(sorted_values, q):
    k = min(len(sorted_values) - 1, max(0, int(round(q * (len(sorted_values) - 1)))))
    return sorted_values[k]


def summary(replicas, offsets):
    """(crossing, its bootstrap standard deviation, 2.5 %, 97.5 %) at the study's stiffness
    (offsets None: the quick preset's)."""
    r30, r60 = mean_pair(replicas)
    d30, d60 = (0.0, 0.0) if offsets is None else mean_pair(offsets)
    draws = bootstrap(replicas, offsets)
    mean = sum(draws) / len(draws)
    sd = (sum((x - mean) ** 2 for x in draws) / (len(draws) - 1)) ** 0.5
    return crossing(r30 - d30, r60 - d60), sd, percentile(draws, 0.025), percentile(draws, 0.975)


def main(argv):
    if len(argv) not in (3, 4):
        print(__doc__, file=sys.stderr)
        return 2
    path, pairs_dir = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    shape = argv[3] if len(argv) == 4 else "flat"
    try:
        replicas = replica_ratios(json.loads(path.read_text()), shape)
    except (OSError, ValueError, KeyError) as e:
        print("%s: %s" % (path, e), file=sys.stderr)
        return 2
    offsets = pair_offsets(pairs_dir, shape)
    if len(offsets) < 2:
        print("%s: fewer than two %s pairs with sweeps at 30 and 60 degrees "
              "(validation/quick_vs_study_series.sh makes them)" % (pairs_dir, shape),
              file=sys.stderr)
        return 2
    r30, r60 = mean_pair(replicas)
    d30, d60 = mean_pair(offsets)
    print("| %s | replicas | pairs | ratio 30 / 60 deg | offset 30 / 60 deg (quick - study) "
          "| crossing (deg) | bootstrap sd | 95 %% interval |" % shape)
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for label, offs, o30, o60 in (("quick preset", None, 0.0, 0.0),
                                  ("study's stiffness", offsets, d30, d60)):
        angle, sd, low, high = summary(replicas, offs)
        print("| %s | %d | %s | %.3f / %.3f | %+.4f / %+.4f | %.1f | %.1f | %.1f-%.1f |" % (
            label, len(replicas), "-" if offs is None else str(len(offs)), r30 - o30,
            r60 - o60, o30, o60, angle, sd, low, high))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
