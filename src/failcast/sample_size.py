"""What a sample will cost before it is packed: its particles, the engine's time, memory.

A request for tens of millions of particles used to start silently.  The
config's cross-checks (``failcast.config_checks``) refuse a sample whose
estimate is above ``sample.max_particles``, naming what it would cost, so a
user confirms a large sample by raising that limit.

- **Particles.** Gap-filling packings hold many more small grains than large
  ones: a number density of radii proportional to ``r**-SIZE_EXPONENT``
  between r_min and r_max, filling ``SOLID_FRACTION`` of the cylinder, gives
  the paper's GenGeo counts of the four rocks (1643, 5037, 2636, 4394) within
  13 %.  The project's packer makes 12-17 % fewer, and fewer still in a
  cylinder a few grains across (the smoke sample: 62 against 83).
- **Steps.** The time step follows the smallest grain's mass over its bonds'
  stiffness, ``DT_FACTOR r_min sqrt(density / E_b)`` times ``dt_fraction``
  (the engine's estimate on the smoke samples, within 5 %); the platens close
  at twice ``platen_speed`` (half that over the ramp) until the critical
  strain, and the run goes on past the peak to the stop.
- **Cost.** The engine's wall time per particle-step on one rank and its
  memory per particle, measured from 874 to 62.7k particles
  (docs/performance.md, "Sample size"), at their upper end.
"""

from __future__ import annotations

import math

SOLID_FRACTION = 0.56
SIZE_EXPONENT = 3.5
DT_FACTOR = 0.45
POST_PEAK_FACTOR = 0.2  # steps from the peak to the stop, as a share of those before it
CRITICAL_STRAIN = 0.006  # when the config gives no laboratory value: the rocks' are 0.3-0.5 %
SECONDS_PER_PARTICLE_STEP = 0.2e-6
BYTES_PER_PARTICLE = 26.4e3


def mean_grain_volume(r_min: float, r_max: float) -> float:
    """Mean grain volume (m^3) for radii distributed as ``r**-SIZE_EXPONENT`` on [r_min, r_max]."""
    if math.isclose(r_min, r_max):
        return 4 / 3 * math.pi * r_min**3
    a = SIZE_EXPONENT

    def integral(power: float) -> float:  # of r**power from r_min to r_max
        return (r_max ** (power + 1) - r_min ** (power + 1)) / (power + 1)

    return 4 / 3 * math.pi * integral(3 - a) / integral(-a)


def estimated_particles(geometry: dict) -> int:
    """About how many grains a packing of the cylinder ``geometry`` (m) holds."""
    volume = math.pi * geometry["radius"] ** 2 * geometry["height"]
    return round(SOLID_FRACTION * volume / mean_grain_volume(geometry["r_min"], geometry["r_max"]))


def estimated_steps(
    geometry: dict, E_b: float, loading: dict, critical_strain: float = CRITICAL_STRAIN
) -> int:
    """About how many steps a compression of ``geometry`` takes to its stop (at most max_steps)."""
    time_step = (
        loading["dt_fraction"]
        * DT_FACTOR
        * geometry["r_min"]
        * math.sqrt(geometry["density"] / E_b)
    )
    closing = critical_strain * geometry["height"] / (2 * loading["platen_speed"] * time_step)
    steps = loading["ramp_steps"] / 2 + (1 + POST_PEAK_FACTOR) * closing
    return min(round(steps), loading["max_steps"])


def estimated_rock_steps(rock: dict, geometry: dict, loading: dict) -> int:
    """``estimated_steps`` of a config's rock packed as ``geometry``, to the top of its
    laboratory critical strain."""
    strain = rock["laboratory"].get("critical_strain", [CRITICAL_STRAIN])
    return estimated_steps(geometry, rock["micro"]["E_b"], loading, max(strain))


def cost_text(particles: int, steps: int) -> str:
    """What one run of ``particles`` for ``steps`` steps costs, in words."""
    hours = particles * steps * SECONDS_PER_PARTICLE_STEP / 3600
    if hours < 1:
        duration = f"{hours * 60:.0f} min"
    else:
        duration = f"{hours / 24:.0f} days" if hours > 48 else f"{hours:.1f} h"
    return (
        f"about {particles * BYTES_PER_PARTICLE / 1e9:.1f} GB of memory and {duration} "
        "of engine time per run on one rank"
    )
