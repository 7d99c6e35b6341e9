#!/usr/bin/env python3
"""compare_outputs.py BASE NEW [BIN_A BIN_B]: every file under BASE (written by
validation/outputs.sh) against NEW, byte for byte, after masking what is wall time
(stage_wall_s, a design point's wall_s, steps_per_s, 'done in', the report's wall rows) and the folders' and
binaries' own paths. Exit status 1 when a file differs or is missing."""
import json, os, re, sys
base, new = sys.argv[1], sys.argv[2]
binaries = sys.argv[3:5]
def mask(path, data, root):
    text = data.decode('utf-8', 'replace')
    for binary in binaries:
        text = text.replace(binary, 'BIN')
    text = text.replace(root, 'ROOT')
    name = os.path.basename(path)
    if name in ('results.json', 'point.json'):
        j = json.loads(text)
        if 'provenance' in j:
            j['provenance']['stage_wall_s'] = 'masked'
        # A design's points carry their wall seconds (DEM, sweep).
        for point in j.get('points', []) if isinstance(j.get('points'), list) else []:
            if isinstance(point, dict) and 'wall_s' in point:
                point['wall_s'] = 'masked'
        if 'wall_s' in j:
            j['wall_s'] = 'masked'
        return json.dumps(j, indent=1)
    if name == 'checkpoint.json':
        j = json.loads(text); j['stage_wall_s'] = 'masked'
        return json.dumps(j, indent=1)
    if name == 'diagnostics.csv':
        return '\n'.join(l.rsplit(',', 1)[0] for l in text.splitlines())
    if name == 'report.html':
        text = re.sub(r'\(wall\)</th><td>[0-9.]+ s', '(wall)</th><td>N s', text)
    # Progress lines of a log come at wall-clock intervals.
    text = '\n'.join(l for l in text.split('\n') if not re.match(r'^[a-z/ ]+: \d+(/\d+| s)', l))
    text = re.sub(r'done in \d+ s', 'done in N s', text)
    text = re.sub(r'in [0-9.]+ s', 'in N s', text)
    text = re.sub(r'[0-9.]+ frames/s', 'N frames/s', text)
    text = re.sub(r'(culling|transform|rasterisation|deposit|rays|other) [0-9.]+', r'\1 N', text)
    return text
bad = 0; same = 0
for dirpath, _, files in os.walk(base):
    for f in files:
        a = os.path.join(dirpath, f); rel = os.path.relpath(a, base); b = os.path.join(new, rel)
        if not os.path.exists(b):
            print('MISSING', rel); bad += 1; continue
        da, db = open(a, 'rb').read(), open(b, 'rb').read()
        if da == db:
            same += 1; continue
        if rel.endswith('.pctraj') or rel.endswith('.png'):
            print('DIFFER (binary)', rel); bad += 1; continue
        ma, mb = mask(a, da, base), mask(b, db, new)
        if ma == mb:
            same += 1; print('same after masking', rel)
        else:
            bad += 1
            la, lb = ma.splitlines(), mb.splitlines()
            k = next((i for i in range(min(len(la), len(lb))) if la[i] != lb[i]), min(len(la), len(lb)))
            print('DIFFER', rel, 'line', k + 1); print('  base:', la[k][:300] if k < len(la) else '<end>'); print('  new: ', lb[k][:300] if k < len(lb) else '<end>')
for dirpath, _, files in os.walk(new):
    for f in files:
        rel = os.path.relpath(os.path.join(dirpath, f), new)
        if not os.path.exists(os.path.join(base, rel)):
            print('EXTRA', rel)
print(f'{same} same, {bad} differ')
sys.exit(1 if bad else 0)
