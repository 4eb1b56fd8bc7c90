# `snakemake --cores 2` picks this profile up by default (workflow/profiles is
# not used: this profile sits at profiles/default and is found through
# SNAKEMAKE_PROFILE or `--profile profiles/default`).
cores: 2
printshellcmds: true
keep-going: false
rerun-incomplete: true
