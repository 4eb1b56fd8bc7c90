# failcast: the whole study from config/config.yaml. Run: snakemake --cores 2
from snakemake.utils import min_version

min_version("8.10")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/engine.smk"
include: "workflow/rules/calibrate.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/dataset.smk"
include: "workflow/rules/learn.smk"
include: "workflow/rules/outputs.smk"
include: "workflow/rules/tradeoff.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/size_effect.smk"


rule all:
    default_target: True
    input:
        final_outputs("paper"),


# the generalisation design beside the paper's: `snakemake --cores 2 generalise`
rule generalise:
    input:
        final_outputs("generalise"),
        rules.design_comparison.output,


# one target per rock (paper design): `snakemake --cores 2 rock_rock1`
for rock_id in ROCKS:

    rule:
        name:
            f"rock_{rock_id}"
        input:
            rock_outputs(rock_id),
