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


def _loading_default(key: str):
    return default("loading", key)


@dataclass(frozen=True)
class Loading:
    """How the sample is compressed and recorded (the config's ``loading`` keys)."""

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
    restitution: float = _loading_default("restitution")
    bending_factor: float = _loading_default("bending_factor")
    particle_dumps: bool = False  # final.data (particles, intact bonds) for the sample views

    def __post_init__(self):
        if not 0 < self.dt_fraction:
            raise ValueError(f"loading dt_fraction must be > 0, got {self.dt_fraction}")
        for name in ("platen_speed", "checkpoint_every", "max_steps", "ramp_steps", "contact_delay"):
            if getattr(self, name) <= 0:
                raise ValueError(f"loading {name} must be > 0, got {getattr(self, name)}")
        if self.sort_every < 0:
            raise ValueError(f"loading sort_every must be >= 0 (0: never sort), got {self.sort_every}")
        if self.contact_model not in CONTACT_MODELS:
            raise ValueError(f"loading contact_model must be one of {sorted(CONTACT_MODELS)}, "
                             f"got {self.contact_model!r}")


def sample_of(geometry: dict, sample_settings: dict, seed: int | None = None) -> Sample:
    """A rock's sample from its ``geometry`` and the config's ``sample`` section;
    ``seed`` replaces the section's packing seed."""
    return Sample(**geometry, seed=sample_settings["seed"] if seed is None else seed,
                  gap_tolerance=sample_settings["gap_tolerance"], packer=sample_settings["packer"],
                  gengeo=GenGeoSettings(**sample_settings["gengeo"]))


def micro_of(micro: dict, loading_settings: dict) -> MicroParameters:
    """Bond micro-parameters, with the bond damping of the config's ``loading`` section."""
    return MicroParameters(**micro, damping=loading_settings["bond_damping"])


def loading_of(loading_settings: dict, **overrides) -> Loading:
    """The config's ``loading`` section (less the bond damping) with ``overrides``."""
    settings = {k: v for k, v in loading_settings.items() if k != "bond_damping"}
    return Loading(**{**settings, **overrides})


def run_parameters(geometry: dict, sample_settings: dict, loading_settings: dict, micro: dict,
                   seed: int | None = None, **loading_overrides
                   ) -> tuple[Sample, MicroParameters, Loading]:
    """Everything one run takes, from a rock's geometry and micro-parameters and the
    config's ``sample`` and ``loading`` sections."""
    return (sample_of(geometry, sample_settings, seed), micro_of(micro, loading_settings),
            loading_of(loading_settings, **loading_overrides))
