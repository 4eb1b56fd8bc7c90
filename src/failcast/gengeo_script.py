"""Pack a cylinder with GenGeo, the paper's packer: a standalone script for the system Python.

Debian's ``python3-gengeo`` imports only under ``/usr/bin/python3``, so this
file imports nothing from failcast (nor numpy, which that Python may lack)
and is run as a script::

    /usr/bin/python3 gengeo_script.py --radius 5e-3 --height 20e-3 \\
        --r-min 0.25e-3 --r-max 2e-3 --seed 1 --insert-fails 10000 \\
        --max-iterations 1000 --tolerance 1e-6 --old-seeding --out packing.json

It fills a ``CylinderVol`` (axis z, base at z = 0) with ``InsertGenerator3D``
and writes a JSON file: the settings, the wall time of the packing (s) and the
spheres' centres and radii (m).

GenGeo works in the units it is given, and its ``tolerance`` (the sphere
fit's precision and the allowed overlap) is absolute; the ESyS tutorial's
1e-6 is meant for radii of order one.  So the packing is done in
millimetres and converted back.

Seeding: GenGeo draws from the C library's ``rand()``.  Its own ``seed=True``
reseeds from the clock's microseconds (a new packing every run, never
reproducible); here GenGeo is built with ``seed=False`` and ``srand(seed)``
is called in the same process first, so one seed gives one packing.  Its
lattice seeding switch (``setOldSeeding``) is left uninitialised by GenGeo's
constructors, so it is set explicitly.
"""

import argparse
import ctypes
import ctypes.util
import json
import os
import time

MILLIMETRE = 1e-3  # m: GenGeo's length unit here


def pack(radius, height, r_min, r_max, seed, insert_fails, max_iterations, tolerance, old_seeding):
    """Centres (m), radii (m) and wall time (s) of one GenGeo packing of the cylinder."""
    import gengeo

    libc = ctypes.CDLL(ctypes.util.find_library("c"))
    libc.srand(ctypes.c_uint(seed))
    # GenGeo reports progress on stdout; send it to stderr, away from callers' output
    saved_stdout = os.dup(1)
    os.dup2(2, 1)
    try:
        return _pack_quietly(
            gengeo,
            radius,
            height,
            r_min,
            r_max,
            insert_fails,
            max_iterations,
            tolerance,
            old_seeding,
        )
    finally:
        os.dup2(saved_stdout, 1)
        os.close(saved_stdout)


def _pack_quietly(
    gengeo, radius, height, r_min, r_max, insert_fails, max_iterations, tolerance, old_seeding
):
    scale = 1.0 / MILLIMETRE
    radius, height, r_min, r_max = (value * scale for value in (radius, height, r_min, r_max))
    volume = gengeo.CylinderVol(
        origin=gengeo.Vector3(0.0, 0.0, 0.0),
        axis=gengeo.Vector3(0.0, 0.0, 1.0),
        length=height,
        radius=radius,
    )
    # the neighbour table looks one cell around a point, so cells must exceed
    # a largest sphere's diameter; a margin of cells keeps the cylinder inside
    cell = 2.5 * r_max
    table = gengeo.MNTable3D(
        minPoint=gengeo.Vector3(-radius - cell, -radius - cell, -cell),
        maxPoint=gengeo.Vector3(radius + cell, radius + cell, height + cell),
        gridSize=cell,
        numGroups=1,
    )
    packer = gengeo.InsertGenerator3D(
        minRadius=r_min,
        maxRadius=r_max,
        insertFails=insert_fails,
        maxIterations=max_iterations,
        tolerance=tolerance,
        seed=False,
    )
    packer.setOldSeeding(old_seeding)
    start = time.perf_counter()
    packer.generatePacking(volume=volume, ntable=table, groupID=0)
    seconds = time.perf_counter() - start
    spheres = table.getSphereListFromGroup(0)
    centres = [
        [c.X() * MILLIMETRE, c.Y() * MILLIMETRE, c.Z() * MILLIMETRE]
        for c in (sphere.Centre() for sphere in spheres)
    ]
    radii = [sphere.Radius() * MILLIMETRE for sphere in spheres]
    return centres, radii, seconds


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--radius", type=float, required=True, help="cylinder radius (m)")
    parser.add_argument("--height", type=float, required=True, help="cylinder height (m)")
    parser.add_argument("--r-min", type=float, required=True, help="smallest sphere radius (m)")
    parser.add_argument("--r-max", type=float, required=True, help="largest sphere radius (m)")
    parser.add_argument("--seed", type=int, required=True, help="seed of the C library's rand()")
    parser.add_argument(
        "--insert-fails",
        type=int,
        required=True,
        help="failed insertions in a row that end the packing",
    )
    parser.add_argument(
        "--max-iterations",
        type=int,
        required=True,
        help="iterations of the sphere fit's simplex solver",
    )
    parser.add_argument(
        "--tolerance",
        type=float,
        required=True,
        help="the fit's precision and allowed overlap (mm)",
    )
    parser.add_argument(
        "--old-seeding",
        action="store_true",
        help="GenGeo's older lattice seeding (seed radii over the whole range, "
        "unjittered); without it, the newer one",
    )
    parser.add_argument("--out", required=True, help="JSON file to write")
    args = parser.parse_args(argv)
    if args.seed < 0:
        parser.error(f"--seed must be >= 0, got {args.seed}")
    centres, radii, seconds = pack(
        args.radius,
        args.height,
        args.r_min,
        args.r_max,
        args.seed,
        args.insert_fails,
        args.max_iterations,
        args.tolerance,
        args.old_seeding,
    )
    settings = {
        "insert_fails": args.insert_fails,
        "max_iterations": args.max_iterations,
        "tolerance_mm": args.tolerance,
        "seed": args.seed,
        "old_seeding": args.old_seeding,
        "length_unit_m": MILLIMETRE,
    }
    record = {
        "settings": settings,
        "seconds": seconds,
        "cylinder": {
            "radius": args.radius,
            "height": args.height,
            "r_min": args.r_min,
            "r_max": args.r_max,
        },
        "positions": centres,
        "radii": radii,
    }
    scratch = args.out + ".partial"
    with open(scratch, "w") as handle:
        json.dump(record, handle)
    os.replace(scratch, args.out)


if __name__ == "__main__":
    main()
