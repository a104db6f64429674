#!/usr/bin/env python3
"""Fig. 8 read from a few saved states instead of every crossing (issue 8).

The paper calls a strong contact of the reference strain "persistently strong" across an elapsed
strain if it did not "transition between the strong and weak subsets". It does not say how
often the strong state was looked at. gt-journal reads every journalled crossing, or looks every
`strong_sample_interval` of strain (a uniform grid). This script reads the strong state only at
the snapshots it is given, in order. A contact counts as persistently strong up to snapshot k if
it was strong (f_n above that snapshot's mean over every touching contact, as the journal's
threshold) at the reference and at every given snapshot up to k. A set of snapshots spaced
evenly on a logarithmic axis is the kind a figure drawn on one would come from.

usage: strong_sampled_persistence.py TRIAX.h5 REF_SNAPSHOT SNAPSHOT...
(needs h5dump; no h5py on the project machine)
"""
import sys

from strong_threshold_network import contacts, dataset


def strain_of(path, snapshot):
    """The snapshot's eps11 (negative in compression), from its attribute."""
    return dataset(path, f"/snapshots/{snapshot}/strain", "-a")[0]


def main():
    path, ref_name, later_names = sys.argv[1], sys.argv[2], sys.argv[3:]
    ref = contacts(path, ref_name)
    mean = sum(ref.values()) / len(ref)
    survivors = {p for p in ref if ref[p] > mean}
    count = len(survivors)
    ref_strain = strain_of(path, ref_name)
    print(f"{ref_name} (-eps11 {-ref_strain:.5g}): {len(ref)} contacts, {count} strong")
    for name in later_names:
        c = contacts(path, name)
        later_mean = sum(c.values()) / len(c)
        strong = {p for p, f in c.items() if f > later_mean}
        survivors &= strong
        both = sum(1 for p in ref if ref[p] > mean and p in strong)
        elapsed = ref_strain - strain_of(path, name)
        print(f"{name}: elapsed {elapsed:.5g}: strong at every look so far {100 * len(survivors) / count:.1f} %, "
              f"at both ends {100 * both / count:.1f} %")


if __name__ == "__main__":
    main()
