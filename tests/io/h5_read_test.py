#!/usr/bin/python3
# rockcut: loads a results file with h5py the way docs/user/results-format.md shows, and checks it.
# Usage: h5_read_test.py results.h5 N_DISCS N_FRAMES
import sys

import h5py
import numpy as np


def main(path, n, frames):
    with h5py.File(path, "r") as f:
        assert f["h5md/creator"].attrs["name"] == "rockcut", f["h5md/creator"].attrs["name"]
        assert list(f["h5md"].attrs["version"]) == [1, 1]
        rock = f["particles/rock"]
        assert rock["box"].attrs["dimension"] == 2
        pos = rock["position/value"]          # [frames][N][2]
        assert pos.shape == (frames, n, 2), pos.shape
        steps = rock["position/step"][:]
        assert len(steps) == frames and np.all(np.diff(steps) > 0), steps
        r = rock["radius"][:]
        assert r.shape == (n,) and np.all(r > 0)
        frag = rock["fragment_id/value"][-1]
        assert frag.dtype == np.int32
        speed = rock["speed/value"][-1]
        v = rock["velocity/value"][-1]
        assert np.allclose(speed, np.hypot(v[:, 0], v[:, 1]))
        cracks = {k: f["cracks"][k][:] for k in f["cracks"]}
        assert len({len(c) for c in cracks.values()}) == 1
        hist = {k: f["observables/history"][k][:] for k in f["observables/history"]}
        assert "Fc" in hist and len(hist["Fc"]) == 3
        assert "[rock]" in f["parameters"].attrs["scene_toml"]
        walls = f["walls/value"]
        assert walls.shape[0] == frames and walls.shape[2] == 11
    print("ok", path)


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]))
