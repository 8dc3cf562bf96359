"""Reads a `jettison export --format hdf5` file of test_env_export's run with h5py, as a user's
script would: every state group's datasets are n x 3 or n x 4 arrays (n for time), the columns
hold the test's analytic values exactly, and the flight state is in the group's attributes.
Usage: check_export_h5.py FILE.h5; prints "N states ok" or exits 1 with the first mismatch."""
import sys

import h5py
import numpy as np

G = 9.80665
# the stored layout (src/envelope/env_impl.h): dataset -> first column, width
DATASETS = {
    "time": (0, 1), "store/pos_ned": (1, 3), "store/vel_ned": (4, 3), "store/acc_ned": (7, 3),
    "store/q_ned_from_body": (10, 4), "store/omega_body": (14, 3),
    "store/omega_dot_body": (17, 3), "helicopter/pos_ned": (20, 3),
    "helicopter/q_ned_from_heli": (23, 4), "relative/pos_heli": (27, 3),
    "relative/vel_heli": (30, 3), "relative/acc_heli": (33, 3),
    "relative/q_heli_from_store": (36, 4), "relative/omega_store": (40, 3),
    "relative/omega_dot_store": (43, 3), "helicopter/flapping": (46, 3),
}
# the test's trajectories: (series, state) -> (key, samples)
EXPECTED = {("low", 0): (0, 11), ("low", 2): (2, 7), ("high", 0): (4, 5)}


def analytic(key, c, i):
    t = 0.01 * i
    if c == 0:
        return t
    if c == 3:
        return 0.5 * G * t * t
    if c == 6:
        return G * t
    if c == 9:
        return G
    return 100.0 * key + c + t / 3.0


def check_state(group, key, n):
    for name, (first, k) in DATASETS.items():
        data = group[name][()]
        shape = (n,) if k == 1 else (n, k)
        if data.shape != shape or data.dtype != np.float64:
            sys.exit(f"{group.name}/{name}: shape {data.shape} {data.dtype}, expected {shape}")
        data = data.reshape(n, k)
        for i in range(n):
            for j in range(k):
                if data[i, j] != analytic(key, first + j, i):
                    sys.exit(f"{group.name}/{name}[{i}][{j}] = {data[i, j]!r}")
    for attr in ("V", "R", "S", "dT", "A"):
        if not isinstance(group.attrs[attr], (float, np.floating)):
            sys.exit(f"{group.name}: attribute {attr} is not a number")


def main():
    with h5py.File(sys.argv[1], "r") as f:
        if int(f.attrs["format_version"]) != 1:
            sys.exit("format_version is not 1")
        found = {(s, int(g.split("_")[1])) for s in f for g in f[s]}
        if found != set(EXPECTED):
            sys.exit(f"state groups {sorted(found)}, expected {sorted(EXPECTED)}")
        for (series, state), (key, n) in EXPECTED.items():
            check_state(f[f"{series}/state_{state}"], key, n)
    print(f"{len(EXPECTED)} states ok")


if __name__ == "__main__":
    main()
