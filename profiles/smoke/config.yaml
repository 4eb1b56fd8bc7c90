# CI smoke profile: tiny samples, every rule, a few minutes on 2 cores, into its
# own working directory .smoke/ (beside wherever it is started; --directory DIR
# puts it elsewhere). The paths below are this folder's: Snakemake resolves a
# path that exists here, so `snakemake --profile profiles/smoke` finds the
# Snakefile and the smoke overlay from anywhere (profiles/README.md).
snakefile: ../../Snakefile
configfile: ../../config/smoke.yaml   # over config/config.yaml, which the Snakefile names
directory: .smoke
cores: 2
rerun-incomplete: true
