"""What one compression run is made of: the sample, the bond micro-parameters, the loading.

Plain, validated value objects (SI units) with their defaults taken from the
config schema, and the builders that make them from the config's sections.
Nothing here imports the engine or the packer, so reading a config stays
cheap.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from failcast.schema import default

# LIGGGHTS' normal contact model of unbonded pairs: BONDGRAN's linear spring
# with ESyS-Particle's stiffness from E_b and nu_b, or Hertz with modulus E_b
CONTACT_MODELS = {"linear": "hooke/cylinder", "hertz": "hertz"}

# what packs a sample: the project's packer (failcast.packing) or GenGeo's
PACKERS = ("failcast", "gengeo")

# the engine's conventions a run chooses among (Loading): the first of each is
# ESyS-Particle's, the study's default
PLATEN_SPRINGS = ("radius", "uniform")
LEVER_ARMS = ("esys", "proportional", "radius", "midpoint")
BREAKING_STEPS = ("loaded", "unloaded")

# the study's loading before its physics became ESyS-Particle's (issue 27):
# each key a switch that validation.switch_table turns to ESyS's one at a time
FORMER_STUDY = {
    "platen_spring": "uniform",
    "platen_friction": 0.6,
    "lever_arm": "proportional",
    "breaking_step": "unloaded",
    "restitution": 0.5,
    "bond_damping": 0.05,
}

# the largest time step, as a fraction of the engine's critical estimate, at which
# runs stayed stable (docs/performance.md, "Stability": E and UCS held to 1.4, and
# the runs blew up at 2); the config refuses a larger one whatever dt_safety allows
STABLE_DT_FRACTION = 1.4


def _gengeo_default(key: str):
    return default("sample.gengeo", key)


@dataclass(frozen=True)
class GenGeoSettings:
    """How GenGeo packs (packer ``gengeo``): its constructor's arguments and its
    lattice-seeding switch (the config's ``sample.gengeo``)."""

    insert_fails: int = _gengeo_default("insert_fails")  # failed insertions that end it
    max_iterations: int = _gengeo_default("max_iterations")  # of the sphere fit's solver
    tolerance_mm: float = _gengeo_default("tolerance_mm")  # fit precision, allowed overlap (mm)
    old_seeding: bool = _gengeo_default("old_seeding")  # radii over the whole range

    def __post_init__(self):
        for name in ("insert_fails", "max_iterations", "tolerance_mm"):
            if not getattr(self, name) > 0:
                raise ValueError(f"GenGeo's {name} must be positive, got {getattr(self, name)!r}")


@dataclass(frozen=True)
class Sample:
    """A bonded cylinder's geometry and material (SI), and how it is packed."""

    radius: float
    height: float
    r_min: float
    r_max: float
    density: float
    seed: int
    # bond partners: surface gap <= tolerance * smaller radius
    gap_tolerance: float = default("sample", "gap_tolerance")
    packer: str = default("sample", "packer")
    gengeo: GenGeoSettings = GenGeoSettings()  # used by packer "gengeo"

    def __post_init__(self):
        if self.density <= 0:
            raise ValueError(f"density must be > 0, got {self.density}")
        if self.packer not in PACKERS:
            raise ValueError(f"unknown packer {self.packer!r}; choose one of {', '.join(PACKERS)}")

    @property
    def cross_section(self) -> float:
        """Initial cross-section (m^2): axial stress is platen force over it."""
        return math.pi * self.radius**2


@dataclass(frozen=True)
class MicroParameters:
    """The bond's four parameters (the paper's) plus the optional ones.

    ``stiffness_ratio`` is k_n/k_s = E_b/G_b; left out (None) it follows from
    nu_b as for an isotropic solid, 2(1 + nu_b), ESyS-Particle's relation.
    """

    E_b: float
    nu_b: float
    c_b: float
    tan_phi_b: float
    radius_multiplier: float = default("micro", "radius_multiplier")
    stiffness_ratio: float | None = None
    damping: float = default("loading", "bond_damping")

    def __post_init__(self):
        if self.stiffness_ratio is None:
            object.__setattr__(self, "stiffness_ratio", self.isotropic_stiffness_ratio)
        for name in ("E_b", "c_b", "tan_phi_b", "radius_multiplier", "stiffness_ratio"):
            if getattr(self, name) <= 0:
                raise ValueError(f"micro-parameter {name} must be > 0, got {getattr(self, name)}")
        # the contact model (Hertz, whose Poisson's ratio is nu_b) needs 0 <= nu_b <= 0.5
        if not 0.0 <= self.nu_b < 0.5:
            raise ValueError(f"micro-parameter nu_b must lie in [0, 0.5), got {self.nu_b}")
        if self.damping < 0:
            raise ValueError(f"micro-parameter damping must be >= 0, got {self.damping}")

    @property
    def isotropic_stiffness_ratio(self) -> float:
        """k_n/k_s of an isotropic bond of Poisson's ratio nu_b: 2(1 + nu_b)."""
        return 2.0 * (1.0 + self.nu_b)

    def rock_parameters(self) -> dict:
        """The parameters that describe the rock (damping is a numerical setting)."""
        return {k: v for k, v in asdict(self).items() if k != "damping"}

    def describe(self) -> str:
        """The rock's parameters in a line, the moduli in GPa and MPa, for a log."""
        shown = {"E_b": ("GPa", 1e-9), "c_b": ("MPa", 1e-6)}
        return ", ".join(
            f"{name} {value * shown[name][1]:.4g} {shown[name][0]}"
            if name in shown
            else f"{name} {value:.4g}"
            for name, value in self.rock_parameters().items()
        )


def _loading_default(key: str):
    return default("loading", key)


@dataclass(frozen=True)
class Loading:
    """How the sample is compressed and recorded (the config's ``loading`` keys,
    less ``bond_damping``, which ``MicroParameters.damping`` carries)."""

    platen_speed: float = _loading_default("platen_speed")
    ramp_steps: int = _loading_default("ramp_steps")
    dt_fraction: float = _loading_default("dt_fraction")
    dt_safety: float = _loading_default("dt_safety")
    checkpoint_every: int = _loading_default("checkpoint_every")
    window_samples: int = _loading_default("window_samples")
    stop_fraction: float = _loading_default("stop_fraction")
    min_stop_strain: float = _loading_default("min_stop_strain")
    max_steps: int = _loading_default("max_steps")
    skin_fraction: float = _loading_default("skin_fraction")
    contact_delay: int = _loading_default("contact_delay")
    sort_every: int = _loading_default("sort_every")
    friction: float = _loading_default("friction")
    contact_model: str = _loading_default("contact_model")
    platen_stiffness: float = _loading_default("platen_stiffness")
    platen_spring: str = _loading_default("platen_spring")
    platen_friction: float = _loading_default("platen_friction")
    lever_arm: str = _loading_default("lever_arm")
    breaking_step: str = _loading_default("breaking_step")
    restitution: float = _loading_default("restitution")
    viscosity: float = _loading_default("viscosity")  # 1/s, translation and rotation
    bending_factor: float = _loading_default("bending_factor")
    dump_every: int = _loading_default("dump_every")  # particle frames (failcast.dumps); 0: none
    particle_dumps: bool = False  # final.data (particles, intact bonds) for the sample views
    break_catalogue: bool = True  # the engine's breaks.parquet (off: the benchmark's baseline)

    def __post_init__(self):
        if not 0 < self.dt_fraction:
            raise ValueError(f"loading dt_fraction must be > 0, got {self.dt_fraction}")
        for name in (
            "platen_speed",
            "checkpoint_every",
            "max_steps",
            "ramp_steps",
            "contact_delay",
        ):
            if getattr(self, name) <= 0:
                raise ValueError(f"loading {name} must be > 0, got {getattr(self, name)}")
        if self.dump_every < 0:
            raise ValueError(
                f"loading dump_every must be >= 0 (0: no frames), got {self.dump_every}"
            )
        if self.sort_every < 0:
            raise ValueError(
                f"loading sort_every must be >= 0 (0: never sort), got {self.sort_every}"
            )
        for name, allowed in (
            ("contact_model", tuple(CONTACT_MODELS)),
            ("platen_spring", PLATEN_SPRINGS),
            ("lever_arm", LEVER_ARMS),
            ("breaking_step", BREAKING_STEPS),
        ):
            if getattr(self, name) not in allowed:
                raise ValueError(
                    f"loading {name} must be one of {', '.join(allowed)}, "
                    f"got {getattr(self, name)!r}"
                )
        for name in ("platen_friction", "viscosity"):
            if getattr(self, name) < 0:
                raise ValueError(f"loading {name} must be >= 0, got {getattr(self, name)}")


def sample_of(geometry: dict, sample_settings: dict, seed: int | None = None) -> Sample:
    """A rock's sample from its ``geometry`` and the config's ``sample`` section;
    ``seed`` replaces the section's packing seed."""
    return Sample(
        **geometry,
        seed=sample_settings["seed"] if seed is None else seed,
        gap_tolerance=sample_settings["gap_tolerance"],
        packer=sample_settings["packer"],
        gengeo=GenGeoSettings(**sample_settings["gengeo"]),
    )


def micro_of(micro: dict, loading_settings: dict) -> MicroParameters:
    """Bond micro-parameters, with the bond damping of the config's ``loading`` section."""
    return MicroParameters(**micro, damping=loading_settings["bond_damping"])


def loading_of(loading_settings: dict, **overrides) -> Loading:
    """The config's ``loading`` section (less the bond damping) with ``overrides``."""
    settings = {k: v for k, v in loading_settings.items() if k != "bond_damping"}
    return Loading(**{**settings, **overrides})


def run_parameters(
    geometry: dict,
    sample_settings: dict,
    loading_settings: dict,
    micro: dict,
    seed: int | None = None,
    **loading_overrides,
) -> tuple[Sample, MicroParameters, Loading]:
    """Everything one run takes, from a rock's geometry and micro-parameters and the
    config's ``sample`` and ``loading`` sections."""
    return (
        sample_of(geometry, sample_settings, seed),
        micro_of(micro, loading_settings),
        loading_of(loading_settings, **loading_overrides),
    )
