"""The compression deck of one run, rendered from ``liggghts_templates/compression.in``:
the bond style's options, the platens' springs, the damping, the window statistics."""

from __future__ import annotations

from pathlib import Path

from failcast import dumps
from failcast.atomic import write_text
from failcast.datafile import read_data_file, write_data_file
from failcast.deck import COMPRESSION_DECK, render, write_platen_stl
from failcast.parameters import CONTACT_MODELS, Loading, MicroParameters, Sample

# atom types the compression deck declares: the particles' (1) and the platens'
# material (2), whose friction is its own (liggghts_templates/compression.in)
DECK_ATOM_TYPES = 2
BREAKS_FILE = "breaks.txt"  # what the deck's fix bond/breaks writes in the run folder


def write_deck_sample(sample_file: Path, data_file: Path) -> None:
    """The deck's copy of a packed sample: the same spheres and bonds, declaring the
    platens' material as a second atom type."""
    write_data_file(
        data_file,
        read_data_file(sample_file),
        "a sample and its platens' material",
        atom_types=DECK_ATOM_TYPES,
    )


def platen_modulus(micro: MicroParameters, loading: Loading) -> float:
    """Modulus K (Pa) of the platen spring pi r K that a particle of radius r
    meets (``loading.platen_spring`` radius, ESyS-Particle's wall; uniform: r is
    r_max for every particle): an r_max particle meets an r_max bond's normal
    stiffness, pi/2 E_b r_max, times ``loading.platen_stiffness``."""
    return loading.platen_stiffness * micro.E_b / 2


def _bond_style_options(loading: Loading) -> str:
    """The bond style's keywords that differ from the engine's defaults (ESyS-Particle's):
    a deck that needs none also runs on a build without them (the engine benchmark's
    baselines)."""
    options = {
        "contact_delay": (loading.contact_delay, 1),
        "lever_arm": (loading.lever_arm, "esys"),
        "breaking_step": (loading.breaking_step, "loaded"),
    }
    return " ".join(
        f"{key} {value}"
        for key, (value, engine_default) in options.items()
        if value != engine_default
    )


def _global_damping(loading: Loading) -> str:
    if loading.viscosity == 0:
        return "# no global damping (loading.viscosity 0)"
    return (
        f"fix damping     all damping/global linear {loading.viscosity!r} "
        f"rotational {loading.viscosity!r}"
    )


def render_compression_deck(
    folder: Path, sample: Sample, stats: dict, micro: MicroParameters, loading: Loading
) -> Path:
    folder = Path(folder)
    half_width = 1.5 * sample.radius
    write_platen_stl(folder / "top.stl", half_width, sample.height, "top")
    write_platen_stl(folder / "bottom.stl", half_width, 0.0, "bottom")
    skin = loading.skin_fraction * sample.r_min
    modulus = platen_modulus(micro, loading)
    longest_bond = 2 * sample.r_max * (1 + sample.gap_tolerance)
    parameters = {
        "bonds_per_atom": stats["max_bonds_per_particle"],
        "comm_cutoff": longest_bond + skin,
        "data_file": "sample.data",
        "skin": skin,
        "contact_model": CONTACT_MODELS[loading.contact_model],
        "contact_E": micro.E_b,
        "contact_nu": micro.nu_b,
        "restitution": loading.restitution,
        "friction": loading.friction,
        "platen_friction": loading.platen_friction,
        "bending_factor": loading.bending_factor,
        "dt_safety": loading.dt_safety,
        "bond_options": _bond_style_options(loading),
        "bond_coeff_options": (
            ""
            if micro.stiffness_ratio == micro.isotropic_stiffness_ratio
            else f"stiffness_ratio {micro.stiffness_ratio!r}"
        ),
        "platen_modulus": modulus,
        # a frictionless platen has no tangential part (ESyS-Particle's wall)
        "platen_shear_modulus": modulus / (2 * (1 + micro.nu_b))
        if loading.platen_friction
        else 0.0,
        "platen_options": (
            "" if loading.platen_spring == "radius" else f"reference_radius {sample.r_max!r}"
        ),
        "global_damping": _global_damping(loading),
        "E_b": micro.E_b,
        "nu_b": micro.nu_b,
        "c_b": micro.c_b,
        "tan_phi_b": micro.tan_phi_b,
        "radius_multiplier": micro.radius_multiplier,
        "bond_damping": micro.damping,
        "top_stl": "top.stl",
        "bottom_stl": "bottom.stl",
        "height": sample.height,
        "cross_section": sample.cross_section,
        "checkpoint_every": loading.checkpoint_every,
        "dt_fraction": loading.dt_fraction,
        **window_sampling(loading.checkpoint_every, loading.window_samples),
        "platen_speed": loading.platen_speed,
        "ramp_steps": loading.ramp_steps,
        "checkpoint_file": "checkpoints.txt",
        "final_state": _final_state_commands(loading.particle_dumps),
        "break_catalogue": (
            f"fix breaks all bond/breaks {BREAKS_FILE}"
            if loading.break_catalogue
            else "# no break catalogue"
        ),
        "particle_dump": dumps.dump_commands(loading.dump_every),
        "stop_fraction": loading.stop_fraction,
        "min_stop_strain": loading.min_stop_strain,
        "max_steps": loading.max_steps,
        "sort_every": loading.sort_every,
    }
    deck = folder / "in.compression"
    write_text(deck, render(COMPRESSION_DECK, parameters))
    return deck


def window_sampling(checkpoint_every: int, samples: int) -> dict:
    """Every how many steps, and how often, the window statistics sample a checkpoint
    interval: ``samples`` times when that divides the interval, else every step."""
    every = checkpoint_every // samples if checkpoint_every % samples == 0 else 1
    return {"window_every": every, "window_samples": checkpoint_every // every}


def _final_state_commands(wanted: bool) -> str:
    """After failure: a data file of the particles and the bonds still intact
    (broken bonds have type 0, which write_data leaves out)."""
    return "write_data final.data" if wanted else "# no final-state data file"
