#!/usr/bin/env python3
"""The loading so far of a gt-triax run, read from its checkpoint (OUTPUT.checkpoint,
/records/series, the layout of triax.yaml's /series) or from a finished triax.h5 (/series).

Prints every Nth row: -eps11, p, q/p, the friction angle phi = asin((s1 - s3) / (s1 + s3))
of the principal stresses (as gt-report computes it), void ratio and inertial number; then the peak of phi so far and
the quasi-static measures over the rows read. Uses h5dump (hdf5-tools), no Python HDF5 module.

usage: partial_series.py FILE [EVERY]
"""
import math
import subprocess
import sys
import tempfile


def dataset(path, name):
    """Every value of one dataset, row-major (h5dump -o writes the bare values)."""
    with tempfile.NamedTemporaryFile(mode="r", suffix=".txt") as out:
        subprocess.run(["h5dump", "-y", "-w", "0", "-o", out.name, "-d", name, path], check=True,
                       capture_output=True, text=True)
        text = out.read()
    return [float(token) for token in text.replace("\n", ",").split(",") if token.strip()]


def principal(a11, a22, a33, a12, a13, a23):
    """Eigenvalues of a symmetric 3x3 matrix, largest first (Smith 1961, closed form)."""
    off = a12 * a12 + a13 * a13 + a23 * a23
    mean = (a11 + a22 + a33) / 3.0
    if off == 0.0:
        return sorted([a11, a22, a33], reverse=True)
    b11, b22, b33 = a11 - mean, a22 - mean, a33 - mean
    scale = math.sqrt((b11 * b11 + b22 * b22 + b33 * b33 + 2.0 * off) / 6.0)
    det = (b11 * (b22 * b33 - a23 * a23) - a12 * (a12 * b33 - a23 * a13) + a13 * (a12 * a23 - b22 * a13))
    r = max(-1.0, min(1.0, det / (2.0 * scale ** 3)))
    angle = math.acos(r) / 3.0
    largest = mean + 2.0 * scale * math.cos(angle)
    smallest = mean + 2.0 * scale * math.cos(angle + 2.0 * math.pi / 3.0)
    return [largest, 3.0 * mean - largest - smallest, smallest]


def main():
    path = sys.argv[1]
    every = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    root = "/records/series" if path.endswith(".checkpoint") else "/series"
    strain = dataset(path, root + "/strain")
    stress = dataset(path, root + "/stress")
    void = dataset(path, root + "/void_ratio")
    inertial = dataset(path, root + "/inertial_number")
    unbalanced = dataset(path, root + "/unbalanced_force_ratio")
    kinetic = dataset(path, root + "/kinetic_energy")
    elastic = dataset(path, root + "/elastic_energy")
    rows = len(void)
    assert len(strain) == 3 * rows and len(stress) == 6 * rows, "series lengths disagree"
    print(f"{'-eps11':>8} {'p (Pa)':>10} {'q/p':>7} {'phi (deg)':>9} {'e':>7} {'I':>9}")
    peak = (-1.0, 0.0)
    for k in range(rows):
        s1, s2, s3 = stress[6 * k], stress[6 * k + 1], stress[6 * k + 2]
        p = (s1 + s2 + s3) / 3.0
        q = s1 - 0.5 * (s2 + s3)
        high, _, low = principal(*stress[6 * k:6 * k + 6])
        phi = math.degrees(math.asin((high - low) / (high + low)))
        axial = -strain[3 * k]
        if phi > peak[0]:
            peak = (phi, axial)
        if k % every == 0 or k == rows - 1:
            print(f"{axial:8.4f} {p:10.4g} {q / p:7.4f} {phi:9.2f} {void[k]:7.4f} {inertial[k]:9.3e}")
    ratio = [(kinetic[2 * k] + kinetic[2 * k + 1]) / elastic[k] for k in range(rows) if elastic[k] > 0]
    print(f"rows {rows}; -eps11 reached {-strain[3 * (rows - 1)]:.4f}")
    print(f"peak phi so far {peak[0]:.2f} deg at -eps11 {peak[1]:.4f}")
    print(f"max I {max(inertial):.3e}; max kinetic/elastic {max(ratio):.3e}; "
          f"mean unbalanced-force ratio {sum(unbalanced) / rows:.3e}")


if __name__ == "__main__":
    main()
