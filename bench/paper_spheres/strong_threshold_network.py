#!/usr/bin/env python3
"""Fig. 8 with the strong threshold taken over the load-bearing network (issue 8).

Our strong contacts are those with f_n above the mean over every touching contact. If the
paper's mean were over the network only (rattlers, bodies with fewer than 2 contacts among
non-rattlers, removed iteratively, as libs/dem/diagnostics does), its threshold would be
higher. This compares the two on a loading's snapshots: the mean at the reference, and the
fraction of the reference's strong set that is strong again at later snapshots ("both ends":
what snapshots can tell; the journal's continuous reading needs the run itself).

usage: strong_threshold_network.py TRIAX.h5 REF_SNAPSHOT LATER_SNAPSHOT...
(needs h5dump; no h5py on the project machine)
"""
import re
import subprocess
import sys


def dataset(path, name, kind="-d"):
    """The values of dataset `name` (kind "-a": of attribute `name`) as floats."""
    text = subprocess.run(["h5dump", "-y", "-w", "0", "-m", "%.17g", kind, name, path],
                          check=True, capture_output=True, text=True).stdout
    body = text[text.index("DATA {") + 6:]
    body = body[:body.index("}")]
    return [float(x) for x in re.findall(r"[-+0-9.eE]+", body)]


def contacts(path, snapshot):
    ids = [int(x) for x in dataset(path, f"/snapshots/{snapshot}/contact_particle_id")]
    fn = dataset(path, f"/snapshots/{snapshot}/contact_normal_force")
    assert len(ids) == 2 * len(fn)
    return {tuple(sorted(p)): f for p, f in zip(zip(ids[0::2], ids[1::2]), fn) if f > 0}


def network(c, k=2):
    alive = set(c)
    while True:
        degree = {}
        for a, b in alive:
            degree[a] = degree.get(a, 0) + 1
            degree[b] = degree.get(b, 0) + 1
        keep = {p for p in alive if degree[p[0]] >= k and degree[p[1]] >= k}
        if keep == alive:
            return alive
        alive = keep


def main():
    path, ref_name, later_names = sys.argv[1], sys.argv[2], sys.argv[3:]
    ref = contacts(path, ref_name)
    net = network(ref)
    mean_all = sum(ref.values()) / len(ref)
    mean_net = sum(ref[p] for p in net) / len(net)
    strong_all = [p for p in ref if ref[p] > mean_all]
    strong_net = [p for p in net if ref[p] > mean_net]
    print(f"{ref_name}: {len(ref)} contacts, {len(net)} in the network; mean f_n {mean_all:.6g} N over all, "
          f"{mean_net:.6g} N over the network ({mean_net / mean_all:.4f}x); strong {len(strong_all)} / {len(strong_net)}")
    for name in later_names:
        c = contacts(path, name)
        cn = network(c)
        later_all = sum(c.values()) / len(c)
        later_net = sum(c[p] for p in cn) / len(cn)
        both_all = sum(1 for p in strong_all if c.get(p, 0.0) > later_all) / len(strong_all)
        both_net = sum(1 for p in strong_net if p in cn and c[p] > later_net) / len(strong_net)
        print(f"{name}: strong at both ends {100 * both_all:.1f} % (mean over all), {100 * both_net:.1f} % (over the network)")


if __name__ == "__main__":
    main()
