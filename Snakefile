# failcast: the whole study from config/config.yaml. Run: snakemake --cores 2
from snakemake.utils import min_version

min_version("9.17")  # a function as a rule's priority


# the checkout's own config, wherever the working directory (--directory) is
configfile: f"{workflow.basedir}/config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/engine.smk"
include: "workflow/rules/calibrate.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/dataset.smk"
include: "workflow/rules/learn.smk"
include: "workflow/rules/outputs.smk"
include: "workflow/rules/events.smk"
include: "workflow/rules/tradeoff.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/size_effect.smk"


rule all:
    default_target: True
    input:
        final_outputs("paper"),
        rules.summary.output,


# the generalisation design beside the paper's: `snakemake --cores 2 generalise`
rule generalise:
    input:
        final_outputs("generalise"),
        rules.design_comparison.output,


# beside the study: the other feature sets, the definitions of failure, transfer
# across rocks, every kind of cross validation: `snakemake --cores 2 compare`
rule compare:
    input:
        compared_outputs("paper"),


# one target per rock (paper design): `snakemake --cores 2 rock_rock1`
for rock_id in ROCKS:

    rule:
        name:
            f"rock_{rock_id}"
        input:
            rock_outputs(rock_id),


# a target that names no rule and no file is refused with the targets there are
refuse_unknown_targets()
