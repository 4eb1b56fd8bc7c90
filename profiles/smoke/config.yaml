# CI smoke profile: tiny samples, every rule, a few minutes on 2 cores.
# Run it in its own working directory so its products never mix with the
# default study's: snakemake --profile profiles/smoke --directory .smoke
cores: 2
configfile: [config/config.yaml, config/smoke.yaml]
rerun-incomplete: true
