"""Splits a `perf record -e cpu-clock` profile of bench_pan into the DEM step's passes by the
inlined frames of each sample's address (`addr2line -i`): the release profile keeps line tables,
so a sample inside an inlined kernel is told by the functions it was inlined from.
usage: passes.py PERF_DATA BINARY         (bench/roofline/README.md)"""
import collections, re, subprocess, sys

RULES = [
    ("rebuild", ["rebuild", "push_partners", "carry_history", "reset_pairs", "CellList", "group_by_tablet", "index_by_tablet", "list_wall", "running_sum"]),
    ("renumber", ["renumber", "enter_internal", "leave_internal", "order::"]),
    ("overlap test", ["pair_touches", "mark_touching"]),
    ("walls", ["wall_contact", "wall_forces", "wall_overlap"]),
    ("contacts", ["touching_pair_contacts", "touching_pair_contact", "contact_force", "add_to_record", "PairChunk"]),
    ("load sums", ["of_tablet"]),
    ("rotor", ["rotate_about_axis", "free_rotor", "sin_cos", "body_momentum", "turn_about"]),
    ("spheres and kicks", ["place_spheres", "kick_and_move", "advance", "sphere_centre", "tablet_pass"]),
    ("setup", ["fill", "settle", "carry_over", "clump", "serde", "json", "read_state", "SolidGrid"]),
]

def run(*args):
    """The standard output of a command."""
    return subprocess.run(args, capture_output=True, text=True).stdout

def main():
    """Prints each pass's share of the samples taken inside the timed steps."""
    data, binary = sys.argv[1], sys.argv[2]
    name = binary.split("/")[-1]
    m = re.search(r"\[(0x[0-9a-f]+)\((0x[0-9a-f]+)\) @ (0x[0-9a-f]+) [^\]]*\]: r-xp \S*" + name,
                  run("perf", "script", "-i", data, "--show-mmap-events"))
    start, page_offset = int(m.group(1), 16), int(m.group(3), 16)
    delta = 0
    for line in run("readelf", "-lW", binary).splitlines():
        f = line.split()
        if f[:1] == ["LOAD"] and "E" in f[6:-1]:
            delta = int(f[2], 16) - int(f[1], 16)
    count, outside = collections.Counter(), 0
    for line in run("perf", "script", "-i", data, "-F", "ip,dso").splitlines():
        f = line.split()
        if len(f) < 2:
            continue
        if name in f[1]:
            count[int(f[0], 16) - start + page_offset + delta] += 1
        else:
            outside += 1
    frames, cur = {}, None
    for line in run("addr2line", "-f", "-i", "-C", "-e", binary, "-a", *["0x%x" % a for a in count]).splitlines():
        if line.startswith("0x"):
            cur = int(line, 16); frames[cur] = []
        else:
            frames[cur].append(line)
    tally = collections.Counter()
    for address, n in count.items():
        names = " | ".join(frames.get(address, []))
        label = next((l for l, words in RULES if any(w in names for w in words)), None)
        tally[label or "other: " + frames.get(address, ["?"])[0][:50]] += n
    tally["outside the binary (kernel, libc, libm)"] = outside
    setup = tally.pop("setup", 0)
    total = sum(tally.values())
    print("samples %d (setup %d left out)" % (total, setup))
    for label, n in tally.most_common(14):
        print("%-55s %5.1f %%" % (label, 100 * n / total))

main()
