# CI smoke profile: tiny samples, every rule, a few minutes on 2 cores.
# Its products go to .smoke/ (the working directory, relative to this profile),
# so they never mix with the default study's results/.
cores: 2
configfile: [config/config.yaml, config/smoke.yaml]
directory: ../../.smoke
rerun-incomplete: true
