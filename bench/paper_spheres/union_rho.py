#!/usr/bin/env python3
"""What Spearman's rho over the *union* of two top-10 % sets says (the paper's Fig. 10 measure).

The paper ranks the dominant chains at the reference strain and at a later strain, takes the
union of the two sets and correlates the two rankings over it. Over a union, even chain forces
that are unrelated between the two strains give a strongly negative rho: a chain in the
reference's top 10 % but not in the later one's is high-then-ordinary, and one in the later top
10 % only is ordinary-then-high. This script draws N candidate chains with Gaussian intensities
x (reference) and y = c x + sqrt(1 - c^2) e (later) of correlation c over all candidates, keeps
the union of both top fractions and prints rho over it, so a measured rho can be read back as
the correlation c over all candidates that it implies. Plain Python (no numpy on the target
machine); seed fixed, so the output is reproducible.

    bench/paper_spheres/union_rho.py [--candidates N] [--top 0.1]
"""
import argparse
import math
import random


def ranks(values):
    order = sorted(range(len(values)), key=values.__getitem__)
    out = [0.0] * len(values)
    for rank, index in enumerate(order):
        out[index] = float(rank)
    return out


def pearson(a, b):
    n = len(a)
    ma, mb = sum(a) / n, sum(b) / n
    sab = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    return sab / math.sqrt(sum((x - ma) ** 2 for x in a) * sum((y - mb) ** 2 for y in b))


def union_rho(c, n, top, rng):
    x = [rng.gauss(0, 1) for _ in range(n)]
    y = [c * xi + math.sqrt(1 - c * c) * rng.gauss(0, 1) for xi in x]
    qx, qy = sorted(x)[int((1 - top) * n)], sorted(y)[int((1 - top) * n)]
    union = [i for i in range(n) if x[i] >= qx or y[i] >= qy]
    return pearson(ranks([x[i] for i in union]), ranks([y[i] for i in union])), len(union)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--candidates", type=int, default=50000)
    parser.add_argument("--top", type=float, default=0.1)
    args = parser.parse_args()
    rng = random.Random(1)
    print(f"{args.candidates} candidates, top {args.top:g} of each ranking, rho over the union")
    print("  c (all candidates)   union size   rho over the union")
    for c in (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95):
        rho, size = union_rho(c, args.candidates, args.top, rng)
        print(f"  {c:18.2f}   {size:10d}   {rho:+.3f}")


if __name__ == "__main__":
    main()
