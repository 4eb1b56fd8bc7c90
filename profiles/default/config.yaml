# Snakemake picks this profile up by itself (its default workflow profile is
# profiles/default): the main job is `snakemake --cores 2`.
cores: 2
keep-going: false
rerun-incomplete: true
