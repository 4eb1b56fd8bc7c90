"""Uniaxial compression of a failcast sample in ESyS-Particle 2.3.5.

A standalone program for ESyS-Particle's own interpreter: Debian's
``esysparticle`` embeds the system Python and ESyS's modules, so this file
imports nothing from failcast and nothing installed by pip.  Run it as::

    mpirun --allow-run-as-root -np <workers + 1> esysparticle esys_driver.py run.json

(ESyS's master rank only steers the workers, so a run needs at least two
ranks).  ``run.json`` is written by ``failcast.validation.esys_runs`` in SI units:

- ``data_file``: a failcast data file (``failcast.datafile``): positions,
  diameters, density and bonds; ``checkpoints``, ``summary``: the outputs' paths;
- ``height``, ``radius`` (m): the sample, for strain and the cross-section;
- ``time_step`` (s), ``platen_speed`` (m/s per platen), ``ramp_steps``,
  ``checkpoint_every``, ``stop_fraction``, ``min_stop_strain``, ``max_steps``:
  the loading of ``liggghts_templates/compression.in``;
- ``E_b``, ``c_b`` (Pa), ``nu_b``, ``tan_phi_b``: BrittleBeamPrms;
- ``friction``: Coulomb coefficient of unbonded contacts (static = dynamic);
- ``wall_modulus`` (Pa): NRotElasticWallPrms normalK (a particle of radius r
  meets a wall spring of pi r normalK);
- ``linear_viscosity``, ``rotational_viscosity`` (1/s): LinDampingPrms and
  RotDampingPrms, left out when zero;
- ``skin`` (m): the neighbour search's Verlet distance; ``workers``: ESyS worker
  processes, the domain split along the axis.

ESyS has no built-in units: the model is built in mm, N and ms (mass in g,
stress in MPa, as the paper ran it) and every checkpoint is written back in
SI, with the LIGGGHTS deck's columns and definitions (one reader and one
macro-properties for both engines), less the deck's window statistics: each
of their 100 samples per interval would gather all particles from the workers.
"""

import json
import math
import os
import sys
import time
import traceback

# SI value times factor = value in ESyS's mm-N-ms units (base: mm, N, ms).
TO_ESYS = {
    "length": 1e3,  # m -> mm
    "time": 1e3,  # s -> ms
    "force": 1.0,  # N -> N
    "mass": 1e3,  # kg -> g  (N ms^2 / mm)
    "stress": 1e-6,  # Pa -> MPa  (N / mm^2)
    "density": 1e-6,  # kg/m^3 -> g/mm^3
    "velocity": 1.0,  # m/s -> mm/ms
    "energy": 1e3,  # J -> N mm
    "rate": 1e-3,  # 1/s -> 1/ms (viscosities, angular velocities)
}

# the deck's checkpoint columns up to the kinetic energy (failcast.quantities)
CHECKPOINT_COLUMNS = [
    "step",
    "time",
    "displacement",
    "strain",
    "stress",
    "lateral_strain",
    "mid_strain",
    "vx_mean",
    "vx_std",
    "vy_mean",
    "vy_std",
    "vz_mean",
    "vz_std",
    "bonds",
    "broken_bonds",
    "particles",
    "kinetic_energy",
]
BOND_GROUP = "bonds"
BOND_TAG = 1


class DriverError(RuntimeError):
    """The input does not describe a run this driver can make."""


def to_esys(value, quantity):
    """An SI value in ESyS's mm-N-ms units."""
    return value * TO_ESYS[quantity]


def to_si(value, quantity):
    """A value in ESyS's mm-N-ms units in SI."""
    return value / TO_ESYS[quantity]


def read_sample(path):
    """Particles and bonds of a failcast data file, in SI.

    Returns ``(particles, bonds, box)``: particles as ``(x, y, z, radius,
    density)`` tuples in atom-ID order (IDs must run 1..N), bonds as
    zero-based index pairs, box as ``((xlo, xhi), (ylo, yhi), (zlo, zhi))``.
    """
    counts, box, sections, current = {}, {}, {}, None
    with open(path) as handle:
        next(handle)  # title line
        for number, raw in enumerate(handle, start=2):
            words = raw.split("#")[0].split()
            if not words:
                continue
            if words[0] in ("Atoms", "Bonds"):
                current = sections.setdefault(words[0], [])
            elif current is None and len(words) == 2 and words[1] in ("atoms", "bonds"):
                counts[words[1]] = int(words[0])
            elif current is None and len(words) == 4 and words[2].endswith("lo"):
                box[words[2][0]] = (float(words[0]), float(words[1]))
            elif current is not None:
                current.append((number, words))
    atoms = sorted(sections.get("Atoms", []), key=lambda entry: int(entry[1][0]))
    if [int(words[0]) for _, words in atoms] != list(range(1, len(atoms) + 1)):
        raise DriverError(f"{path}: atom IDs must run 1..N without gaps")
    if len(atoms) != counts.get("atoms"):
        raise DriverError(f"{path}: header says {counts.get('atoms')} atoms, found {len(atoms)}")
    particles = []
    for number, words in atoms:
        if len(words) < 8:
            raise DriverError(
                f"{path}:{number}: an atom line needs 'id type x y z diameter density molecule'"
            )
        x, y, z, diameter, density = (float(w) for w in words[2:7])
        particles.append((x, y, z, diameter / 2, density))
    bonds = []
    for number, words in sections.get("Bonds", []):
        i, j = int(words[2]) - 1, int(words[3]) - 1
        if not (0 <= i < len(particles) and 0 <= j < len(particles)) or i == j:
            raise DriverError(f"{path}:{number}: bond between atoms {words[2]} and {words[3]}")
        bonds.append((i, j))
    if len(bonds) != counts.get("bonds", 0):
        raise DriverError(f"{path}: header says {counts.get('bonds', 0)} bonds, found {len(bonds)}")
    if sorted(box) != ["x", "y", "z"]:
        raise DriverError(f"{path}: box bounds missing")
    return particles, bonds, (box["x"], box["y"], box["z"])


def speed_factor(step, ramp_steps):
    """Fraction of the platen speed during ``step`` (1, 2, ...): the deck's linear ramp."""
    return step / ramp_steps if step < ramp_steps else 1.0


def lateral_strain(initial, current, height):
    """Least-squares ``u_r = eps r`` over the particles whose initial height lies
    in the middle half of the sample (the deck's definition).

    ``initial`` and ``current`` map a particle to its ``(x, y, z)``; ``current``
    may lack particles (the sum runs over those present)."""
    numerator = denominator = 0.0
    for key, (x, y, z) in current.items():
        x0, y0, z0 = initial[key]
        if 0.25 * height < z0 < 0.75 * height:
            numerator += x * x0 + y * y0 - x0 * x0 - y0 * y0
            denominator += x0 * x0 + y0 * y0
    return numerator / denominator if denominator > 0 else 0.0


def mid_strain(initial, current, height):
    """Axial strain of the middle half, compression positive: the least-squares
    ``u_z = -eps (z0 - height/2) + c`` over the particles whose initial height
    lies in the middle half of the sample (the deck's definition)."""
    sums = [0.0] * 5  # count, z0, z0^2, u, u z0 (z0 from mid-height)
    for key, (_, _, z) in current.items():
        z0 = initial[key][2]
        if 0.25 * height < z0 < 0.75 * height:
            centred, displacement = z0 - 0.5 * height, z - z0
            for k, value in enumerate(
                (1.0, centred, centred * centred, displacement, displacement * centred)
            ):
                sums[k] += value
    count, z0, z02, u, u_z0 = sums
    spread = count * z02 - z0 * z0
    return (z0 * u - count * u_z0) / spread if spread > 0 else 0.0


def mean_and_std(values):
    """Mean and population standard deviation (the deck's sqrt(<v^2> - <v>^2))."""
    n = len(values)
    mean = sum(values) / n
    mean_square = sum(v * v for v in values) / n
    return mean, math.sqrt(abs(mean_square - mean * mean))


def checkpoint_row(step, settings, walls, particles, initial, intact_bonds, total_bonds):
    """One checkpoint in SI from ESyS state in mm-N-ms.

    ``walls`` is ``(top_z, bottom_z, top_force_z, bottom_force_z)``, the forces
    as ESyS reports them: what the wall exerts on the particles (``CWall``
    accumulates the particles' share with the sign flipped);
    ``particles`` a list of ``(id, position, velocity, angular_velocity, mass,
    radius)`` tuples; ``initial`` maps an id to its initial position."""
    height = to_esys(settings["height"], "length")
    area = math.pi * to_esys(settings["radius"], "length") ** 2
    top_z, bottom_z, top_force, bottom_force = walls
    displacement = height - (top_z - bottom_z)
    kinetic = 0.0
    velocities = ([], [], [])
    positions = {}
    for pid, position, velocity, spin, mass, radius in particles:
        positions[pid] = position
        for axis in range(3):
            velocities[axis].append(velocity[axis])
        inertia = 0.4 * mass * radius * radius
        kinetic += 0.5 * mass * sum(v * v for v in velocity) + 0.5 * inertia * sum(
            w * w for w in spin
        )
    features = [value for axis in velocities for value in mean_and_std(axis)]
    broken = total_bonds - intact_bonds
    return [
        step,
        to_si(step * to_esys(settings["time_step"], "time"), "time"),
        to_si(displacement, "length"),
        displacement / height,
        to_si(0.5 * (bottom_force - top_force) / area, "stress"),
        lateral_strain(initial, positions, height),
        mid_strain(initial, positions, height),
        *(to_si(value, "velocity") for value in features),
        broken / total_bonds if total_bonds else 0.0,
        broken,
        len(particles),
        to_si(kinetic, "energy"),
    ]


def format_row(row):
    return " ".join(str(value) if isinstance(value, int) else repr(float(value)) for value in row)


def _last_count(path):
    """The last value an ESyS SUM field saver wrote (it appends one line per save)."""
    with open(path) as handle:
        lines = [line for line in handle if line.strip()]
    return int(round(float(lines[-1]))), len(lines)


def build_model(settings, particles, bonds, box, count_file):
    """An ESyS model of the sample between two platens, in mm-N-ms (needs ESyS).

    Returns the simulation and each particle's initial position (mm).  The
    number of intact bonds is saved to ``count_file`` at step 0 and at every
    checkpoint."""
    from esys.lsm import (
        BrittleBeamPrms,
        FrictionPrms,
        InteractionScalarFieldSaverPrms,
        LinDampingPrms,
        LsmMpi,
        NRotElasticWallPrms,
        RotDampingPrms,
        RotSphere,
    )
    from esys.lsm.geometry import TaggedIdConnection
    from esys.lsm.util import BoundingBox, Vec3

    workers = int(settings["workers"])
    skin = to_esys(settings["skin"], "length")
    sim = LsmMpi(numWorkerProcesses=workers, mpiDimList=[1, 1, workers])
    r_max = max(to_esys(p[3], "length") for p in particles)
    longest_bond = max(
        (math.dist(particles[i][:3], particles[j][:3]) for i, j in bonds), default=0.0
    )
    # cells must hold every contact and every bond, with the Verlet margin
    sim.initNeighbourSearch(
        particleType="RotSphere",
        gridSpacing=max(2 * r_max, to_esys(longest_bond, "length")) + 2 * skin,
        verletDist=skin,
    )
    sim.setTimeStepSize(to_esys(settings["time_step"], "time"))
    sim.setNumTimeSteps(int(settings["max_steps"]))
    sim.setSpatialDomain(
        BoundingBox(
            Vec3(*(to_esys(lo, "length") for lo, _ in box)),
            Vec3(*(to_esys(hi, "length") for _, hi in box)),
        )
    )
    initial = {}
    for pid, (x, y, z, radius, density) in enumerate(particles):
        position = tuple(to_esys(c, "length") for c in (x, y, z))
        r = to_esys(radius, "length")
        mass = 4.0 / 3.0 * math.pi * to_esys(density, "density") * r**3
        sim.createParticle(RotSphere(id=pid, posn=Vec3(*position), radius=r, mass=mass))
        initial[pid] = position
    # the explicit bond list: ESyS bonds exactly the pairs failcast bonded
    sim.createConnections([TaggedIdConnection(i, j, BOND_TAG) for i, j in bonds])
    sim.createInteractionGroup(
        BrittleBeamPrms(
            name=BOND_GROUP,
            youngsModulus=to_esys(settings["E_b"], "stress"),
            poissonsRatio=settings["nu_b"],
            cohesion=to_esys(settings["c_b"], "stress"),
            tanAngle=settings["tan_phi_b"],
            tag=BOND_TAG,
        )
    )
    sim.createInteractionGroup(
        FrictionPrms(
            name="friction",
            youngsModulus=to_esys(settings["E_b"], "stress"),
            poissonsRatio=settings["nu_b"],
            dynamicMu=settings["friction"],
            staticMu=settings["friction"],
        )
    )
    sim.createExclusion(interactionName1=BOND_GROUP, interactionName2="friction")
    wall_modulus = to_esys(settings["wall_modulus"], "stress")
    height = to_esys(settings["height"], "length")
    for name, z, normal in (("bottom", 0.0, 1.0), ("top", height, -1.0)):
        sim.createWall(name=name, posn=Vec3(0.0, 0.0, z), normal=Vec3(0.0, 0.0, normal))
        sim.createInteractionGroup(
            NRotElasticWallPrms(name=f"{name}_repel", wallName=name, normalK=wall_modulus)
        )
    if settings["linear_viscosity"] > 0:
        sim.createInteractionGroup(
            LinDampingPrms(
                name="linear_damping",
                viscosity=to_esys(settings["linear_viscosity"], "rate"),
                maxIterations=100,
            )
        )
    if settings["rotational_viscosity"] > 0:
        sim.createInteractionGroup(
            RotDampingPrms(
                name="rotational_damping",
                viscosity=to_esys(settings["rotational_viscosity"], "rate"),
                maxIterations=100,
            )
        )
    # intact bonds, summed over the workers by ESyS (one line per save, appended)
    if os.path.exists(count_file):
        os.remove(count_file)
    sim.createFieldSaver(
        InteractionScalarFieldSaverPrms(
            interactionName=BOND_GROUP,
            fieldName="count",
            fileName=count_file,
            fileFormat="SUM",
            beginTimeStep=0,
            endTimeStep=int(settings["max_steps"]),
            timeStepIncr=int(settings["checkpoint_every"]),
        )
    )
    return sim, initial


def compress(sim, settings, initial, bonds, count_file, table):
    """Close the platens step by step, write a checkpoint row to ``table`` every
    ``checkpoint_every`` steps, stop by the deck's rule; return ``(steps, peak)``."""
    from esys.lsm.util import Vec3

    dt = to_esys(settings["time_step"], "time")
    speed = to_esys(settings["platen_speed"], "velocity")
    every = int(settings["checkpoint_every"])
    table.write(" ".join(CHECKPOINT_COLUMNS) + "\n")
    peak, step = 0.0, 0
    while True:
        step += 1
        move = speed * speed_factor(step, settings["ramp_steps"]) * dt
        sim.moveWallBy("top", Vec3(0.0, 0.0, -move))
        sim.moveWallBy("bottom", Vec3(0.0, 0.0, move))
        sim.runTimeStep()
        if step == 1:
            with open(count_file) as handle:  # saved before the first step
                listed = int(round(float(handle.readline())))
            if listed != len(bonds):
                raise DriverError(f"ESyS holds {listed} bonds of the {len(bonds)} listed")
        if step % every:
            continue
        intact, saves = _last_count(count_file)
        if saves != step // every + 1:
            raise DriverError(
                f"{count_file}: {saves} saves at step {step}, expected {step // every + 1}"
            )
        state = [
            (
                p.getId(),
                p.getPosn().toTuple(),
                p.getVelocity().toTuple(),
                p.getAngularVelocity().toTuple(),
                p.getMass(),
                p.getRad(),
            )
            for p in sim.getParticleList()
        ]
        walls = (
            sim.getWallPosition("top")[2],
            sim.getWallPosition("bottom")[2],
            sim.getWallForce("top")[2],
            sim.getWallForce("bottom")[2],
        )
        row = checkpoint_row(step, settings, walls, state, initial, intact, len(bonds))
        table.write(format_row(row) + "\n")
        table.flush()
        strain, stress = row[3], row[4]
        peak = max(peak, stress)
        if stress < settings["stop_fraction"] * peak and strain > settings["min_stop_strain"]:
            return step, peak
        if step >= int(settings["max_steps"]):
            return step, peak


def run(settings):
    """Build the model, compress it, write the checkpoint table and the summary
    (each atomically: a partial file renamed when complete)."""
    particles, bonds, box = read_sample(settings["data_file"])
    folder = os.path.dirname(os.path.abspath(settings["checkpoints"]))
    count_file = os.path.join(folder, "esys_intact_bonds.txt")
    sim, initial = build_model(settings, particles, bonds, box, count_file)
    started = time.perf_counter()
    with open(settings["checkpoints"] + ".partial", "w") as table:
        steps, peak = compress(sim, settings, initial, bonds, count_file, table)
    loop_seconds = time.perf_counter() - started
    version = sim.getLsmVersion()
    sim.exit()
    os.replace(settings["checkpoints"] + ".partial", settings["checkpoints"])
    summary = {
        "esys_version": version,
        "particles": len(particles),
        "bonds": len(bonds),
        "workers": int(settings["workers"]),
        "time_step": settings["time_step"],
        "steps": steps,
        "loop_seconds": loop_seconds,
        "peak_stress": peak,
    }
    with open(settings["summary"] + ".partial", "w") as handle:
        json.dump(summary, handle, indent=2)
        handle.write("\n")
    os.replace(settings["summary"] + ".partial", settings["summary"])


def main(argv):
    if len(argv) != 2:
        raise DriverError(f"usage: esysparticle {argv[0]} run.json")
    with open(argv[1]) as handle:
        settings = json.load(handle)
    run(settings)


if __name__ == "__main__":
    # No sys.exit on success: esysparticle ends MPI properly only when the
    # script runs to its end.  On an error the workers would wait for the
    # master's next command for ever; leaving at once makes mpirun stop them.
    try:
        main(sys.argv)
    except BaseException:
        traceback.print_exc()
        sys.stderr.flush()
        os._exit(1)
