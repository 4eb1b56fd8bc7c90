"""Studies that check the study's own choices, with targets outside ``rule all``.

- ``tradeoff``, with ``learning_curve``: run time against error of the numerical
  settings, and the scores against the study's size (``snakemake tradeoff``);
- ``size_effect``: one rock at several linear sizes (``snakemake size_effect``);
- ``esys_runs``, with ``esys_driver`` and ``esys_report``: one sample in this engine and in
  ESyS-Particle, the paper's engine (``snakemake esys_validation``).
"""
