"""A cheap rock for tests: a few hundred particles that fail within ~10,000 steps."""

from failcast.simulation import Loading, MicroParameters, Sample

SMALL_CYLINDER = Sample(radius=2.5e-3, height=10e-3, r_min=0.3e-3, r_max=0.6e-3,
                        density=2500.0, seed=11)
SMALL_ROCK = MicroParameters(E_b=20e9, nu_b=0.25, c_b=40e6, tan_phi_b=1.0)
# a small sample fails within ~10,000 steps: checkpoints closer than the study's 1000
SMALL_LOADING = Loading(checkpoint_every=250)
